//! The planner's process: started without a shell in a process group of its own, stdin and
//! stdout piped, stderr copied to a bounded log file, and killed — its whole group, and every
//! process that inherited its marker — (then reaped) whenever the harness lets go of it, so no
//! process is left behind on success, error, timeout, panic or a signal to the harness.
//!
//! Reading a line with a deadline needs a second thread: a blocking read cannot time out, so a
//! reader thread owns stdout and sends each line over a channel that the harness waits on with
//! `recv_timeout`, checking between waits whether the program itself has exited (a grandchild
//! that inherited stdout keeps the pipe open after the program is gone). Writing has a
//! deadline too: stdin is non-blocking and a full pipe is waited on with `poll`, so a program
//! that stops reading cannot stall the harness.

use std::collections::{BTreeMap, VecDeque};
use std::fs::File;
use std::io::{BufRead, BufReader, Read, Write};
use std::os::fd::AsRawFd;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How much of the program's stderr is kept for error messages.
const STDERR_TAIL_BYTES: usize = 4096;
/// Longest reply line accepted; longer output is garbage (and would exhaust memory).
pub const MAX_LINE_BYTES: usize = 64 << 20;
/// The stderr log keeps the first this many bytes …
pub const LOG_HEAD_BYTES: usize = 1 << 20;
/// … and the last this many, with a note of how much was cut between them.
pub const LOG_TAIL_BYTES: usize = 1 << 20;
/// How often a wait for a reply checks whether the program has exited.
const EXIT_POLL: Duration = Duration::from_millis(20);
/// How long a line written just before the program exited may take to come through.
const LAST_LINE_GRACE: Duration = Duration::from_millis(100);
/// How long the log is given to be completed after the program is killed.
const LOG_FLUSH_GRACE: Duration = Duration::from_secs(1);
/// The environment variable that marks every process a planner starts, so that descendants
/// that left its process group (`setsid`) are found and killed too.
pub const MARKER_ENV: &str = "SWARMBENCH_PLANNER";

/// What to start.
#[derive(Debug, Clone, PartialEq)]
pub struct Spawn {
    /// Program and arguments; never given to a shell.
    pub command: Vec<String>,
    pub cwd: PathBuf,
    /// Added to (not replacing) the harness's environment.
    pub env: BTreeMap<String, String>,
    /// Where stderr is copied; `None` keeps only the tail in memory.
    pub stderr_log: Option<PathBuf>,
}

impl Spawn {
    /// The command line as a user would type it (each argument quoted when it needs to be),
    /// printed before the program is started.
    pub fn display(&self) -> String {
        self.command.iter().map(|a| quote(a)).collect::<Vec<_>>().join(" ")
    }
}

fn quote(a: &str) -> String {
    let plain = !a.is_empty() && a.chars().all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if plain {
        a.to_string()
    } else {
        format!("'{}'", a.replace('\'', r"'\''"))
    }
}

/// Why no line came.
#[derive(Debug, Clone, PartialEq)]
pub enum RecvError {
    Timeout,
    /// The program ended (its status, if it could be read).
    Closed(String),
    TooLong,
    Io(String),
}

/// Why a line could not be written.
#[derive(Debug, Clone, PartialEq)]
pub enum SendError {
    /// The program did not take the line before the deadline: `written` of `total` bytes went.
    Timeout {
        written: usize,
        total: usize,
    },
    /// The program closed its stdin (it has ended, typically).
    Closed,
    Io(String),
}

type Line = Result<Vec<u8>, RecvError>;

/// The programs running now, as (process group, marker): what a signal to the harness kills.
struct Live {
    groups: Vec<(i32, String)>,
    /// Set once the harness is shutting down: no program starts after it.
    closed: bool,
}

static LIVE: Mutex<Live> = Mutex::new(Live { groups: Vec::new(), closed: false });
static NEXT_MARKER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

fn live() -> std::sync::MutexGuard<'static, Live> {
    LIVE.lock().unwrap_or_else(|e| e.into_inner())
}

/// Kills every running planner program and its descendants, and refuses to start new ones:
/// what the harness does when it is told to stop (SIGINT, SIGTERM, SIGHUP).
pub fn kill_all() {
    let mut l = live();
    l.closed = true;
    for (pgid, marker) in l.groups.drain(..) {
        kill_group(pgid, &marker);
    }
}

/// SIGKILL to process group `pgid` and to every process carrying `marker`.
fn kill_group(pgid: i32, marker: &str) {
    // SAFETY: kill(2) with a negative pid signals a process group; no memory is touched.
    unsafe { libc::kill(-pgid, libc::SIGKILL) };
    kill_marked(marker);
}

/// Kills the processes whose environment holds `MARKER_ENV=marker` (same user only: others'
/// environments are unreadable, and they are not ours to kill).
fn kill_marked(marker: &str) {
    let needle = format!("{MARKER_ENV}={marker}\0").into_bytes();
    let Ok(rd) = std::fs::read_dir("/proc") else { return };
    let me = std::process::id();
    for e in rd.flatten() {
        let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else { continue };
        if pid == me {
            continue;
        }
        let Ok(env) = std::fs::read(e.path().join("environ")) else { continue };
        if env.windows(needle.len()).any(|w| w == needle.as_slice()) || env.ends_with(&needle[..needle.len() - 1]) {
            // SAFETY: kill(2) on a pid; no memory is touched.
            unsafe { libc::kill(pid as i32, libc::SIGKILL) };
        }
    }
}

/// A running planner program.
pub struct Process {
    child: Child,
    marker: String,
    stdin: Option<ChildStdin>,
    lines: Receiver<Line>,
    tail: Arc<Mutex<VecDeque<u8>>>,
    stderr_done: Receiver<()>,
    reaped: Option<ExitStatus>,
    /// Whether the group has been killed (once is enough).
    killed: bool,
}

impl Process {
    /// Starts the program. A relative program path with a `/` is taken relative to `cwd`
    /// (explicitly, since `Command` leaves that platform-dependent); a bare name is looked up
    /// on `PATH`.
    pub fn start(spec: &Spawn) -> Result<Self, String> {
        let Some(program) = spec.command.first() else {
            return Err("`command` is empty".into());
        };
        let program_path = Path::new(program);
        let program =
            if program.contains('/') && program_path.is_relative() { spec.cwd.join(program_path) } else { program_path.to_path_buf() };
        let stderr_log = match &spec.stderr_log {
            Some(path) => {
                if let Some(dir) = path.parent() {
                    std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
                }
                Some(File::create(path).map_err(|e| format!("creating the stderr log {}: {e}", path.display()))?)
            }
            None => None,
        };
        let marker = format!("{}.{}", std::process::id(), NEXT_MARKER.fetch_add(1, std::sync::atomic::Ordering::Relaxed));
        let mut command = Command::new(&program);
        command
            .args(&spec.command[1..])
            .current_dir(&spec.cwd)
            .envs(&spec.env)
            .env(MARKER_ENV, &marker)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .process_group(0);
        // SAFETY: between fork and exec only async-signal-safe calls: the harness blocks its
        // stop signals in every thread (a dedicated thread waits for them), and the program
        // must not inherit that mask.
        unsafe {
            command.pre_exec(|| {
                let mut none: libc::sigset_t = std::mem::zeroed();
                libc::sigemptyset(&mut none);
                libc::pthread_sigmask(libc::SIG_SETMASK, &none, std::ptr::null_mut());
                Ok(())
            });
        }
        // Registered under the lock it is started under, so a stop signal cannot fall between
        // the start and the registration and leave the program running.
        let mut child = {
            let mut l = live();
            if l.closed {
                return Err("the harness is shutting down".into());
            }
            let child = command.spawn().map_err(|e| format!("`{}` (cwd {}): {e}", program.display(), spec.cwd.display()))?;
            l.groups.push((child.id() as i32, marker.clone()));
            child
        };
        let stdin = child.stdin.take().expect("stdin is piped");
        set_nonblocking(&stdin).map_err(|e| format!("making the program's stdin non-blocking: {e}"))?;
        let stdout = child.stdout.take().expect("stdout is piped");
        let stderr = child.stderr.take().expect("stderr is piped");
        let (tx, lines) = mpsc::channel();
        std::thread::Builder::new()
            .name("external-stdout".into())
            .spawn(move || read_lines(stdout, tx))
            .map_err(|e| format!("starting the reader thread: {e}"))?;
        let tail = Arc::new(Mutex::new(VecDeque::new()));
        let t = Arc::clone(&tail);
        let (done_tx, stderr_done) = mpsc::channel();
        std::thread::Builder::new()
            .name("external-stderr".into())
            .spawn(move || {
                copy_stderr(stderr, stderr_log, t);
                let _ = done_tx.send(());
            })
            .map_err(|e| format!("starting the stderr thread: {e}"))?;
        Ok(Self { stdin: Some(stdin), child, marker, lines, tail, stderr_done, reaped: None, killed: false })
    }

    /// The operating system's id of the program (tests check it is gone afterwards); also its
    /// process group's id.
    pub fn id(&self) -> u32 {
        self.child.id()
    }

    /// Writes one line (a newline is appended), giving up at `deadline`.
    pub fn send(&mut self, line: &[u8], deadline: Option<Instant>) -> Result<(), SendError> {
        let stdin = self.stdin.as_mut().ok_or(SendError::Closed)?;
        let mut buf = Vec::with_capacity(line.len() + 1);
        buf.extend_from_slice(line);
        buf.push(b'\n');
        let mut off = 0;
        while off < buf.len() {
            match stdin.write(&buf[off..]) {
                Ok(0) => return Err(SendError::Closed),
                Ok(n) => off += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                    let wait = match deadline {
                        Some(d) => d.saturating_duration_since(Instant::now()),
                        None => Duration::from_secs(3600),
                    };
                    if wait.is_zero() {
                        return Err(SendError::Timeout { written: off, total: buf.len() });
                    }
                    let mut fd = libc::pollfd { fd: stdin.as_raw_fd(), events: libc::POLLOUT, revents: 0 };
                    let ms = wait.as_millis().saturating_add(1).min(i32::MAX as u128) as i32;
                    // SAFETY: one valid pollfd for the duration of the call.
                    unsafe { libc::poll(&mut fd, 1, ms) };
                }
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => return Err(SendError::Closed),
                Err(e) => return Err(SendError::Io(e.to_string())),
            }
        }
        Ok(())
    }

    /// The next line of stdout, waiting until `deadline` (`None`: no deadline).
    pub fn recv(&mut self, deadline: Option<Instant>) -> Result<Vec<u8>, RecvError> {
        loop {
            let left = deadline.map(|d| d.saturating_duration_since(Instant::now()));
            match self.lines.recv_timeout(left.unwrap_or(EXIT_POLL).min(EXIT_POLL)) {
                Ok(Ok(line)) => return Ok(line),
                Ok(Err(RecvError::Closed(_))) | Err(RecvTimeoutError::Disconnected) => return Err(RecvError::Closed(self.exit_status())),
                Ok(Err(e)) => return Err(e),
                Err(RecvTimeoutError::Timeout) => {
                    if self.has_exited() {
                        // A line written just before the exit may still be on its way.
                        return match self.lines.recv_timeout(LAST_LINE_GRACE) {
                            Ok(Ok(line)) => Ok(line),
                            _ => Err(RecvError::Closed(self.exit_status())),
                        };
                    }
                    if left.is_some_and(|l| l.is_zero()) {
                        return Err(RecvError::Timeout);
                    }
                }
            }
        }
    }

    /// The last bytes the program wrote to stderr, as text.
    pub fn stderr_tail(&self) -> String {
        let tail = self.tail.lock().unwrap_or_else(|e| e.into_inner());
        let bytes: Vec<u8> = tail.iter().copied().collect();
        String::from_utf8_lossy(&bytes).into_owned()
    }

    /// Closes stdin and gives the program `grace` to exit by itself, then kills its group.
    pub fn finish(&mut self, grace: Duration) {
        self.stdin = None;
        let deadline = Instant::now() + grace;
        while !self.has_exited() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(2));
        }
        self.kill();
    }

    /// Kills the program's group and its marked descendants (if not done yet), reaps the
    /// program and waits a moment for its stderr log to be complete.
    pub fn kill(&mut self) {
        self.stdin = None;
        if !self.killed {
            self.killed = true;
            // The program is not reaped yet (the exit checks use WNOWAIT), so its id still
            // names its group and cannot have been reused.
            kill_group(self.child.id() as i32, &self.marker);
            live().groups.retain(|(pgid, _)| *pgid != self.child.id() as i32);
        }
        if self.reaped.is_none() {
            self.reaped = self.child.wait().ok();
        }
        let _ = self.stderr_done.recv_timeout(LOG_FLUSH_GRACE);
    }

    /// Whether the program has exited, without reaping it.
    fn has_exited(&self) -> bool {
        if self.reaped.is_some() {
            return true;
        }
        // SAFETY: waitid with WNOWAIT only reads the child's state into `info`.
        unsafe {
            let mut info: libc::siginfo_t = std::mem::zeroed();
            let rc = libc::waitid(libc::P_PID, self.child.id(), &mut info, libc::WEXITED | libc::WNOHANG | libc::WNOWAIT);
            rc == 0 && info.si_pid() != 0
        }
    }

    /// "exit status: 1", "signal: 9", or "still running" — for error messages. Waits briefly
    /// (stdout closes a moment before the process is gone); kills the group before reaping.
    fn exit_status(&mut self) -> String {
        if let Some(s) = self.reaped {
            return s.to_string();
        }
        let deadline = Instant::now() + Duration::from_millis(500);
        while !self.has_exited() {
            if Instant::now() >= deadline {
                return "stdout closed, process still running".into();
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        self.kill();
        self.reaped.map(|s| s.to_string()).unwrap_or_else(|| "status unknown".into())
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        self.kill();
    }
}

fn set_nonblocking(f: &impl AsRawFd) -> std::io::Result<()> {
    let fd = f.as_raw_fd();
    // SAFETY: fcntl on a descriptor we own.
    unsafe {
        let flags = libc::fcntl(fd, libc::F_GETFL);
        if flags < 0 || libc::fcntl(fd, libc::F_SETFL, flags | libc::O_NONBLOCK) < 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
}

/// The reader thread: one message per line until EOF, an error, or the receiver is gone.
fn read_lines(stdout: impl Read, tx: mpsc::Sender<Line>) {
    let mut reader = BufReader::new(stdout).take(MAX_LINE_BYTES as u64 + 1);
    loop {
        let mut line = Vec::new();
        let res = match reader.read_until(b'\n', &mut line) {
            Ok(0) => Err(RecvError::Closed(String::new())),
            Ok(_) if line.last() != Some(&b'\n') && line.len() > MAX_LINE_BYTES => Err(RecvError::TooLong),
            Ok(_) => {
                if line.last() == Some(&b'\n') {
                    line.pop();
                }
                reader.set_limit(MAX_LINE_BYTES as u64 + 1);
                Ok(line)
            }
            Err(e) => Err(RecvError::Io(e.to_string())),
        };
        let last = res.is_err();
        if tx.send(res).is_err() || last {
            return;
        }
    }
}

/// The stderr log: the first [`LOG_HEAD_BYTES`] go to the file as they come, the rest through
/// a ring of the last [`LOG_TAIL_BYTES`], written after a note of the cut when stderr closes.
struct BoundedLog {
    file: File,
    head: usize,
    ring: VecDeque<u8>,
    cut: u64,
}

impl BoundedLog {
    fn push(&mut self, mut bytes: &[u8]) {
        if self.head < LOG_HEAD_BYTES {
            let k = bytes.len().min(LOG_HEAD_BYTES - self.head);
            // A full disk must not stop the planner: the log is best effort.
            let _ = self.file.write_all(&bytes[..k]);
            self.head += k;
            bytes = &bytes[k..];
        }
        self.ring.extend(bytes);
        let excess = self.ring.len().saturating_sub(LOG_TAIL_BYTES);
        self.ring.drain(..excess);
        self.cut += excess as u64;
    }

    fn close(mut self) {
        if self.cut > 0 {
            let note = format!(
                "\n[swarmbench: {} bytes of stderr cut here; the log keeps the first {LOG_HEAD_BYTES} and the last {LOG_TAIL_BYTES} bytes]\n",
                self.cut
            );
            let _ = self.file.write_all(note.as_bytes());
        }
        let (a, b) = self.ring.as_slices();
        let _ = self.file.write_all(a).and_then(|_| self.file.write_all(b));
    }
}

/// The stderr thread: copies everything to the bounded log and keeps the tail.
fn copy_stderr(mut stderr: impl Read, log: Option<File>, tail: Arc<Mutex<VecDeque<u8>>>) {
    let mut log = log.map(|file| BoundedLog { file, head: 0, ring: VecDeque::new(), cut: 0 });
    let mut buf = vec![0u8; 1 << 16];
    loop {
        match stderr.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => {
                if let Some(l) = log.as_mut() {
                    l.push(&buf[..n]);
                }
                let mut t = tail.lock().unwrap_or_else(|e| e.into_inner());
                t.extend(&buf[..n]);
                let excess = t.len().saturating_sub(STDERR_TAIL_BYTES);
                t.drain(..excess);
            }
        }
    }
    if let Some(l) = log {
        l.close();
    }
}
