//! Ipopt's `ApplicationReturnStatus` as a Rust enum (values of `IpReturnCodes_inc.h`, 3.11).

/// How an Ipopt solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    SolveSucceeded,
    SolvedToAcceptableLevel,
    InfeasibleProblemDetected,
    SearchDirectionBecomesTooSmall,
    DivergingIterates,
    UserRequestedStop,
    FeasiblePointFound,
    MaximumIterationsExceeded,
    RestorationFailed,
    ErrorInStepComputation,
    MaximumCpuTimeExceeded,
    NotEnoughDegreesOfFreedom,
    InvalidProblemDefinition,
    InvalidOption,
    InvalidNumberDetected,
    UnrecoverableException,
    NonIpoptExceptionThrown,
    InsufficientMemory,
    InternalError,
    /// Rust side: a callback panicked; the panic was caught and the solve stopped.
    CallbackPanicked,
    /// Rust side: the problem's sizes or structure were inconsistent, nothing was solved.
    BadProblem,
    /// A return value this binding does not know.
    Unknown(i32),
}

impl Status {
    /// From the C enum value.
    pub fn from_code(code: i32) -> Self {
        use Status::*;
        match code {
            0 => SolveSucceeded,
            1 => SolvedToAcceptableLevel,
            2 => InfeasibleProblemDetected,
            3 => SearchDirectionBecomesTooSmall,
            4 => DivergingIterates,
            5 => UserRequestedStop,
            6 => FeasiblePointFound,
            -1 => MaximumIterationsExceeded,
            -2 => RestorationFailed,
            -3 => ErrorInStepComputation,
            -4 => MaximumCpuTimeExceeded,
            -10 => NotEnoughDegreesOfFreedom,
            -11 => InvalidProblemDefinition,
            -12 => InvalidOption,
            -13 => InvalidNumberDetected,
            -100 => UnrecoverableException,
            -101 => NonIpoptExceptionThrown,
            -102 => InsufficientMemory,
            -199 => InternalError,
            c => Unknown(c),
        }
    }

    /// Optimal to the tolerance, or to the acceptable tolerance.
    pub fn is_success(self) -> bool {
        matches!(self, Status::SolveSucceeded | Status::SolvedToAcceptableLevel)
    }

    /// Whether Ipopt iterated and the returned x is its last iterate (as opposed to an error
    /// before or outside the iterations, where x may be the start or meaningless).
    pub fn has_iterate(self) -> bool {
        use Status::*;
        matches!(
            self,
            SolveSucceeded
                | SolvedToAcceptableLevel
                | InfeasibleProblemDetected
                | SearchDirectionBecomesTooSmall
                | DivergingIterates
                | UserRequestedStop
                | FeasiblePointFound
                | MaximumIterationsExceeded
                | RestorationFailed
                | ErrorInStepComputation
                | MaximumCpuTimeExceeded
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_to_the_named_statuses() {
        assert_eq!(Status::from_code(0), Status::SolveSucceeded);
        assert_eq!(Status::from_code(-1), Status::MaximumIterationsExceeded);
        assert_eq!(Status::from_code(-13), Status::InvalidNumberDetected);
        assert_eq!(Status::from_code(42), Status::Unknown(42));
        assert!(Status::SolvedToAcceptableLevel.is_success());
        assert!(!Status::MaximumIterationsExceeded.is_success());
    }
}
