//! The per-step table, `steps.parquet`, written as the runs go: each run's records are
//! gathered column by column into batches of [`BATCH_ROWS`] rows, each batch is written as a
//! Parquet part file in the staging folder, and once every run has ended the parts are copied,
//! in run order, into `steps.parquet` as its row groups. No more than one batch per run is in
//! memory, so a run of 10⁵ UAVs over 700 steps (7·10⁷ rows) holds what 65,536 rows take.
//!
//! The columns are the identifying ones of the run (`planner`, the sweep column, the family's,
//! `run`, `seed`; the same on every row of a run) and then [`T::ALL`], in that order.

use crate::columns::step as T;
use crate::error::{Error, Result};
use polars::prelude::*;
use sim::cell::{Cell, Row};
use sim::records::StepRecord;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Rows per batch, and so per part file and row group.
pub const BATCH_ROWS: usize = 1 << 16;

/// The folder of a staging folder that holds the part files while the runs go.
const PARTS: &str = ".steps-parts";

/// One batch of step rows, column by column.
pub struct StepColumns {
    /// The run's identifying cells, the same on each of its rows.
    identity: Row,
    rows: usize,
    ints: [Vec<i64>; 4],
    floats: Vec<Vec<f64>>,
    flags: [Vec<bool>; 3],
    status: Vec<&'static str>,
    lists: Vec<ListPrimitiveChunkedBuilder<Float64Type>>,
}

/// The float columns of a record, in [`T::ALL`] order with the other columns left out.
const FLOATS: [Column_; 26] = [
    T::TIME_S,
    T::P_X,
    T::P_Y,
    T::P_Z,
    T::V_X,
    T::V_Y,
    T::V_Z,
    T::A_X,
    T::A_Y,
    T::A_Z,
    T::PHI_C_RAD,
    T::THETA_C_RAD,
    T::COMPUTE_TIME_S,
    T::COMPUTE_CPU_TIME_S,
    T::SOLVER_TIME_S,
    T::SOLVER_CPU_TIME_S,
    T::STEP_WALL_TIME_S,
    T::OBJECTIVE,
    T::TRAJECTORY_COST,
    T::JOINT_PLAN_COST,
    T::PLANAR_TRAJECTORY_COST,
    T::J_TGT,
    T::J_FORM,
    T::J_CTRL,
    T::MIN_OBSTACLE_DISTANCE,
    T::MIN_NEIGHBOUR_DISTANCE,
];
type Column_ = crate::columns::Column;

fn floats_of(r: &StepRecord) -> [f64; 26] {
    let (p, v, a) = (&r.state.p, &r.state.v, &r.input);
    [
        r.time_s,
        p.x,
        p.y,
        p.z,
        v.x,
        v.y,
        v.z,
        a.x,
        a.y,
        a.z,
        r.phi_c,
        r.theta_c,
        r.compute_time_s,
        r.compute_cpu_time_s,
        r.solver_time_s,
        r.solver_cpu_time_s,
        r.step_wall_time_s,
        r.objective,
        r.trajectory_cost,
        r.joint_plan_cost,
        r.planar_trajectory_cost,
        r.parts.target,
        r.parts.formation,
        r.parts.control,
        r.min_obstacle_distance,
        r.min_neighbour_distance,
    ]
}

/// The list columns, in order.
const LISTS: [Column_; 5] = [T::OBSTACLE_DISTANCES, T::NEIGHBOUR_DISTANCES, T::PRED_X, T::PRED_Y, T::PRED_Z];

impl StepColumns {
    pub fn new(identity: Row) -> Self {
        let mut s = Self {
            identity,
            rows: 0,
            ints: Default::default(),
            floats: Vec::new(),
            flags: Default::default(),
            status: Vec::new(),
            lists: Vec::new(),
        };
        s.clear();
        s
    }

    fn clear(&mut self) {
        self.rows = 0;
        self.ints.iter_mut().for_each(Vec::clear);
        self.floats = vec![Vec::new(); FLOATS.len()];
        self.flags.iter_mut().for_each(Vec::clear);
        self.status.clear();
        self.lists = LISTS.iter().map(|c| ListPrimitiveChunkedBuilder::new(c.name.into(), BATCH_ROWS, 0, DataType::Float64)).collect();
    }

    pub fn len(&self) -> usize {
        self.rows
    }

    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    pub fn push(&mut self, r: &StepRecord) {
        self.rows += 1;
        self.ints[0].push(r.step as i64);
        self.ints[1].push(r.uav as i64 + 1);
        self.ints[2].push(r.iterations as i64);
        self.ints[3].push(r.evaluations as i64);
        for (col, x) in self.floats.iter_mut().zip(floats_of(r)) {
            col.push(x);
        }
        self.flags[0].push(r.input_saturated);
        self.flags[1].push(r.joint_timing);
        self.flags[2].push(r.replanned);
        self.status.push(r.status.as_str());
        self.lists[0].append_slice(&r.obstacle_distances);
        self.lists[1].append_slice(&r.neighbour_distances);
        self.lists[2].append_values_iter(r.prediction.iter().map(|p| p.x));
        self.lists[3].append_values_iter(r.prediction.iter().map(|p| p.y));
        self.lists[4].append_values_iter(r.prediction.iter().map(|p| p.z));
    }

    /// The batch as a frame (identifying columns, then [`T::ALL`]); the batch is emptied.
    pub fn take_frame(&mut self) -> PolarsResult<DataFrame> {
        let n = self.rows;
        let mut columns: Vec<Column> = self.identity.iter().map(|(name, cell)| constant(name, cell, n)).collect();
        let mut floats = std::mem::take(&mut self.floats).into_iter();
        let [step, uav, iterations, evaluations] = std::mem::take(&mut self.ints);
        let [saturated, joint, replanned] = std::mem::take(&mut self.flags);
        let (mut ints, mut flags) =
            ([Some(step), Some(uav), Some(iterations), Some(evaluations)], [Some(saturated), Some(joint), Some(replanned)]);
        let mut lists: Vec<Option<ListPrimitiveChunkedBuilder<Float64Type>>> =
            std::mem::take(&mut self.lists).into_iter().map(Some).collect();
        let mut status = Some(std::mem::take(&mut self.status));
        let int_names = [T::STEP.name, T::UAV.name, T::ITERATIONS.name, T::EVALUATIONS.name];
        let flag_names = [T::INPUT_SATURATED.name, T::JOINT_TIMING.name, T::REPLANNED.name];
        for c in T::ALL {
            let name: PlSmallStr = c.name.into();
            let col = if let Some(k) = int_names.iter().position(|x| *x == c.name) {
                Column::new(name, ints[k].take().expect("each once"))
            } else if let Some(k) = flag_names.iter().position(|x| *x == c.name) {
                Column::new(name, flags[k].take().expect("each once"))
            } else if let Some(k) = LISTS.iter().position(|x| x.name == c.name) {
                lists[k].take().expect("each once").finish().into_column()
            } else if c.name == T::STATUS.name {
                Column::new(name, status.take().expect("once"))
            } else {
                Column::new(name, floats.next().expect("one vector per float column"))
            };
            columns.push(col);
        }
        self.clear();
        DataFrame::new_infer_height(columns)
    }
}

/// A column of `len` copies of `cell`, typed as [`crate::results::tables::frame`] types it.
fn constant(name: &str, cell: &Cell, len: usize) -> Column {
    let name: PlSmallStr = name.into();
    match cell {
        Cell::Str(s) => Column::new(name, vec![s.as_str(); len]),
        Cell::F64(x) => Column::new(name, vec![*x; len]),
        Cell::I64(x) => Column::new(name, vec![*x; len]),
        Cell::Bool(b) => Column::new(name, vec![*b; len]),
        Cell::F64List(v) => {
            let mut b = ListPrimitiveChunkedBuilder::<Float64Type>::new(name, len, len * v.len(), DataType::Float64);
            (0..len).for_each(|_| b.append_slice(v));
            b.finish().into_column()
        }
    }
}

/// One run's share of `steps.parquet`: its batches, written as part files of the staging
/// folder as the run goes.
pub struct RunSteps {
    parts_dir: PathBuf,
    run: usize,
    columns: StepColumns,
    parts: Vec<PathBuf>,
    batch_rows: usize,
}

impl RunSteps {
    /// Run `run`'s steps, with its identifying cells, into the staging folder `stage`.
    pub fn new(stage: &Path, run: usize, identity: Row) -> Self {
        Self::with_batch(stage, run, identity, BATCH_ROWS)
    }

    /// [`Self::new`] with `batch_rows` rows per part (tests write many small parts).
    pub fn with_batch(stage: &Path, run: usize, identity: Row, batch_rows: usize) -> Self {
        Self { parts_dir: stage.join(PARTS), run, columns: StepColumns::new(identity), parts: Vec::new(), batch_rows: batch_rows.max(1) }
    }

    /// Takes one step's records.
    pub fn push_step(&mut self, step: &[StepRecord]) -> Result<()> {
        for r in step {
            self.columns.push(r);
        }
        if self.columns.len() >= self.batch_rows {
            self.write_part()?;
        }
        Ok(())
    }

    fn write_part(&mut self) -> Result<()> {
        let mut df = self.columns.take_frame()?;
        crate::results::open_staging::create_dir_all(&self.parts_dir)
            .map_err(Error::io(format!("creating {}", self.parts_dir.display())))?;
        let path = self.parts_dir.join(format!("run{:06}_{:05}.parquet", self.run, self.parts.len()));
        let file = File::create(&path).map_err(Error::io(format!("creating {}", path.display())))?;
        // A part is read back once, by [`assemble`]: fast compression, not small files.
        ParquetWriter::new(file).with_compression(ParquetCompression::Lz4Raw).finish(&mut df)?;
        self.parts.push(path);
        Ok(())
    }

    /// Writes what is left; the run's part files, in order.
    pub fn finish(mut self) -> Result<Vec<PathBuf>> {
        if !self.columns.is_empty() {
            self.write_part()?;
        }
        Ok(self.parts)
    }
}

/// Writes `out` (`steps.parquet`) from the part files, in the order given, one row group per
/// part, and removes the parts and their folder. Without parts (no run made a step) it is
/// the empty table.
pub fn assemble(parts: &[PathBuf], out: &Path) -> Result<()> {
    let file = File::create(out).map_err(Error::io(format!("creating {}", out.display())))?;
    let Some(first) = parts.first() else {
        ParquetWriter::new(file).finish(&mut DataFrame::empty())?;
        return Ok(());
    };
    let read = |p: &Path| -> Result<DataFrame> {
        let file = File::open(p).map_err(Error::io(format!("opening {}", p.display())))?;
        Ok(ParquetReader::new(file).finish()?)
    };
    let head = read(first)?;
    let schema = head.schema().clone();
    let mut writer = ParquetWriter::new(file).batched(&schema)?;
    writer.write_batch(&head)?;
    drop(head);
    for p in &parts[1..] {
        let df = read(p)?;
        if df.schema() != &schema {
            return Err(Error::Run(format!("{}: its columns differ from the first run's ({})", p.display(), first.display())));
        }
        writer.write_batch(&df)?;
    }
    writer.finish()?;
    // Flushed like every file of the staging folder (crate::results::output::write_file).
    File::open(out).and_then(|f| f.sync_all()).map_err(Error::io(format!("flushing {}", out.display())))?;
    for p in parts {
        std::fs::remove_file(p).map_err(Error::io(format!("removing {}", p.display())))?;
    }
    if let Some(dir) = first.parent() {
        let _ = std::fs::remove_dir(dir);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::runner::{run, Quiet, RunOptions};

    /// Two short flights written as many small parts: steps.parquet holds every record once,
    /// in run and step order, under the identifying columns and then the schema's.
    #[test]
    fn parts_assemble_into_one_table_of_every_record() {
        let mut s = sim::scenarios::load("paper_3uav.toml");
        s.termination.time_cap_s = 1.0;
        let d = tempfile::tempdir().unwrap();
        let mut parts = Vec::new();
        let mut records = Vec::new();
        for k in 0..2 {
            let mut p = sim::registry::planner("apf", &s, &toml::Table::new()).unwrap();
            let rec = run(&s, p.as_mut(), "apf", &RunOptions::default(), &mut Quiet).unwrap();
            let id = crate::results::rows::step_identity("apf", k, Some(("beta2".into(), Cell::F64(0.5 * k as f64))), 7, None);
            let mut w = RunSteps::with_batch(d.path(), k, id, 40);
            for step in rec.records.chunks(s.n_uavs()) {
                w.push_step(step).unwrap();
            }
            parts.extend(w.finish().unwrap());
            records.extend(rec.records);
        }
        let rows = records.len();
        assert_eq!(rows, 2 * 25 * 3);
        // Per run: a part once 14 steps (42 rows) pass 40 rows, then one of the other 11 steps.
        assert_eq!(parts.len(), 4);
        let out = d.path().join("steps.parquet");
        assemble(&parts, &out).unwrap();
        assert!(parts.iter().all(|p| !p.exists()) && !d.path().join(PARTS).exists(), "parts removed");
        let df = ParquetReader::new(File::open(&out).unwrap()).finish().unwrap();
        let names: Vec<String> = df.get_column_names().iter().map(|n| n.to_string()).collect();
        let mut want = vec!["planner".to_string(), "beta2".into(), "run".into(), "seed".into()];
        want.extend(T::ALL.iter().map(|c| c.name.to_string()));
        assert_eq!(names, want);
        assert_eq!(df.height(), rows);
        let f = |c: &str| df.column(c).unwrap().f64().unwrap().into_no_null_iter().collect::<Vec<f64>>();
        let i = |c: &str| df.column(c).unwrap().i64().unwrap().into_no_null_iter().collect::<Vec<i64>>();
        assert_eq!(f("p_y"), records.iter().map(|r| r.state.p.y).collect::<Vec<_>>());
        assert_eq!(f("min_neighbour_distance"), records.iter().map(|r| r.min_neighbour_distance).collect::<Vec<_>>());
        assert_eq!(f("j_ctrl"), records.iter().map(|r| r.parts.control).collect::<Vec<_>>());
        assert_eq!(i("uav"), records.iter().map(|r| r.uav as i64 + 1).collect::<Vec<_>>());
        assert_eq!(i("run"), (0..rows).map(|k| (k / 75) as i64).collect::<Vec<_>>());
        assert_eq!(f("beta2"), (0..rows).map(|k| 0.5 * (k / 75) as f64).collect::<Vec<_>>());
        let ca = df.column("status").unwrap().str().unwrap().clone();
        let status: Vec<String> = (0..ca.len()).map(|k| ca.get(k).unwrap().to_string()).collect();
        assert_eq!(status, records.iter().map(|r| r.status.as_str().to_string()).collect::<Vec<_>>());
        let preds = df.column("pred_z").unwrap().list().unwrap().clone();
        for (k, r) in [0, 1, rows - 1].map(|k| (k, &records[k])) {
            let got: Vec<f64> = preds.get_as_series(k).unwrap().f64().unwrap().into_no_null_iter().collect();
            assert_eq!(got, r.prediction.iter().map(|p| p.z).collect::<Vec<_>>(), "row {k}");
            assert!(!got.is_empty());
        }
    }
}
