//! `artrender grade`: a whole class of submissions, each verified in a child process of its
//! own with the same seed, scored by a rubric, and reported as one table (`index.html`,
//! `grades.csv`, `grades.json`) with a link to each submission's own report.
//!
//! The output folder holds `reports/ENTRY/` (each submission's `verify` report, with the child's
//! `stderr.txt`) and `unpacked/ENTRY/` (archives, unpacked there and never beside the input).
//! Nothing is written inside the submissions folder. A second run with the same output folder
//! grades only the submissions whose content hash changed ([`cache`]).

pub mod cache;
pub mod child;
pub mod class_report;
pub mod find;
pub mod row;
pub mod rubric;

use std::collections::VecDeque;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::{Duration, Instant};

use clap::Args;

use crate::error::{Error, Result};
use crate::files::{ensure_dir, write_atomic};
use crate::gpu::BackendChoice;
use cache::HashParams;
use child::ChildJob;
use class_report::{write_class, Class};
use find::{Entry, Kind};
use row::Row;
use rubric::Rubric;

use crate::glsl::terms::Term;

/// `artrender grade`'s options.
#[derive(Args, Debug)]
pub struct GradeArgs {
    /// The submissions: a folder holding one entry per student (a folder with the six files,
    /// possibly nested, or a student's repository of the WebGL2 course, or a .zip or .tar.gz of
    /// one).
    pub submissions: PathBuf,
    /// The output folder (created if missing; never inside SUBMISSIONS).
    #[arg(short, long, default_value = "artrender-grades")]
    pub output: PathBuf,
    /// Submissions verified at once [default: the cores this machine can run at once].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub jobs: Option<u32>,
    /// The seed every submission is verified with [default: the previous grading's in the
    /// output folder, else drawn afresh and printed]. At most 2^53 - 1.
    #[arg(long, value_parser = clap::value_parser!(u64).range(0..=(1u64 << 53) - 1))]
    pub seed: Option<u64>,
    /// The scale of each submission's verification (as `verify --cases`).
    #[arg(long, default_value_t = DEFAULT_CASES, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub cases: u32,
    /// Read every submission in this naming (course, course-2018) [default: each its own].
    #[arg(long, conflicts_with = "course")]
    pub dialect: Option<String>,
    /// Read every submission as this term's (course, course-2018, spring-2022, ..., fall-2024)
    /// [default: each the term its files show].
    #[arg(long, value_name = "TERM")]
    pub course: Option<String>,
    /// Seconds a submission may take before it is stopped and marked "timed out".
    #[arg(long, default_value_t = 120, value_parser = clap::value_parser!(u64).range(1..=86_400))]
    pub timeout: u64,
    /// A rubric as a TOML file (one `[[item]]` table an item: name, points, file, requires)
    /// [default: the term's, from its table].
    #[arg(long, value_name = "FILE")]
    pub rubric: Option<PathBuf>,
    /// Grade every submission again, changed or not.
    #[arg(long)]
    pub force: bool,
    /// Print the class as one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// GPU backend of every child.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
}

/// `grade`'s default `--cases`: a tenth of `verify`'s, a few seconds a submission on lavapipe.
/// Every slip of the catalogue is caught and named at this scale (`tests/suite/diagnosis.rs` runs
/// each variant at `--cases 10`; the diagnostic batch does not scale with it).
pub const DEFAULT_CASES: u32 = 10;

/// A submission waiting for its child.
struct Pending {
    index: usize,
    job: ChildJob,
}

/// The canonical form of `path`, or of its nearest existing ancestor with the rest appended.
fn canonical(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let mut tail = Vec::new();
    let mut at = abs.as_path();
    loop {
        if let Ok(c) = at.canonicalize() {
            return tail.iter().rev().fold(c, |p, t| p.join(t));
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                tail.push(name.to_os_string());
                at = parent;
            }
            _ => return abs,
        }
    }
}

fn backend_name(b: BackendChoice) -> &'static str {
    match b {
        BackendChoice::Auto => "auto",
        BackendChoice::Vulkan => "vulkan",
        BackendChoice::Gl => "gl",
    }
}

/// Grades the class. Fails only for usage or input errors before any grading (exit 2); every
/// submission's own trouble is its row.
pub fn run(args: &GradeArgs) -> Result<bool> {
    check_args(args)?;
    let (subs, out) = (&args.submissions, &args.output);
    // A bad rubric file is refused before anything is written; the term's is chosen once the
    // submissions' terms are known.
    let given_rubric = args.rubric.as_deref().map(Rubric::from_file).transpose()?;
    let entries = find::entries(subs).map_err(|source| Error::Read {
        path: subs.clone(),
        source,
    })?;
    ensure_dir(out)?;
    let previous = class_report::read_previous(out);
    let seed = seed_of(args, previous.as_ref());
    let mut plan = Plan::new(args, seed, previous.as_ref());
    for e in &entries {
        plan.add(e)?;
    }
    note_same_student(&mut plan.rows);
    let term = class_term(args, &plan.rows);
    note_other_terms(&mut plan.rows, term);
    let rubric = given_rubric.unwrap_or_else(|| match term {
        Some(t) => Rubric::of_term(t),
        None => Rubric::course(),
    });
    let Plan {
        mut rows,
        mut pending,
        unchanged,
        ..
    } = plan;
    let graded = rows.len() - unchanged;
    let to_run = pending.len();
    let jobs = jobs_for(args, to_run);
    share_cores(&mut pending, jobs);
    let not_submissions = graded - to_run;
    eprintln!(
        "grading {} submission{} of {} with seed {seed}, --cases {}, {} at once ({}{} unchanged since the last grading)",
        to_run,
        if to_run == 1 { "" } else { "s" },
        subs.display(),
        args.cases,
        jobs,
        if not_submissions > 0 {
            format!(
                "{not_submissions} {} not a submission; ",
                if not_submissions == 1 { "entry" } else { "entries" }
            )
        } else {
            String::new()
        },
        unchanged
    );

    let mut class = Class {
        complete: false,
        artrender: env!("CARGO_PKG_VERSION").into(),
        submissions: subs.display().to_string(),
        seed,
        cases: args.cases,
        dialect: args.dialect.clone(),
        term: term.map(|t| t.name.to_string()),
        rubric_given: args.rubric.is_some(),
        max_score: rubric.total(),
        rubric,
        graded,
        unchanged,
        summary: String::new(),
        rows: Vec::new(),
    };
    publish(out, &mut class, &rows, false)?;
    let children = Children::start(pending, jobs);
    let bar = progress_bar(to_run);
    let started = Instant::now();
    children.collect(args, &mut class, &mut rows, to_run, bar.as_ref())?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    publish(out, &mut class, &rows, true)?;
    print_class(&class, to_run, started.elapsed().as_secs_f64(), args)?;
    Ok(true)
}

/// Refuses, before anything is written, a submissions path that is not a folder, an output
/// folder inside it, and an unknown `--dialect`.
fn check_args(args: &GradeArgs) -> Result<()> {
    let subs = &args.submissions;
    match std::fs::metadata(subs) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return Err(Error::Usage(format!(
                "{}: is a file, not a folder of submissions",
                subs.display()
            )))
        }
        Err(source) => {
            return Err(Error::Read {
                path: subs.clone(),
                source,
            })
        }
    }
    let out = &args.output;
    if canonical(out).starts_with(canonical(subs)) {
        return Err(Error::Usage(format!(
            "{}: the output folder is inside the submissions folder {}, where nothing is written; give another",
            out.display(),
            subs.display()
        )));
    }
    if let Some(d) = &args.dialect {
        crate::glsl::dialect::Dialect::by_name(d).map_err(Error::Usage)?;
    }
    course_of(args)?;
    Ok(())
}

/// The term `--course` names, if given.
fn course_of(args: &GradeArgs) -> Result<Option<&'static Term>> {
    args.course
        .as_deref()
        .map(crate::glsl::terms::by_name)
        .transpose()
        .map_err(Error::Usage)
}

/// The class's term (its rubric and columns): `--course`'s, else the WebGL2 term most of the
/// graded rows were read as (the earliest where they tie), else `None`, the C++ course, where
/// most rows are of the C++ course.
fn class_term(args: &GradeArgs, rows: &[Row]) -> Option<&'static Term> {
    use crate::glsl::terms::{Era, TERMS};
    if let Ok(Some(t)) = course_of(args) {
        return (t.era == Era::WebGl2).then_some(t);
    }
    let graded = |term: Option<&str>| {
        rows.iter()
            .filter(|r| r.found.is_some() && r.term.as_deref() == term)
            .count()
    };
    let cpp = graded(None);
    TERMS
        .iter()
        .filter(|t| t.era == Era::WebGl2)
        .map(|t| (t, graded(Some(t.name))))
        .filter(|(_, n)| *n > cpp)
        .fold(
            None,
            |best: Option<(&'static Term, usize)>, (t, n)| match best {
                Some((_, m)) if m >= n => best,
                _ => Some((t, n)),
            },
        )
        .map(|(t, _)| t)
}

/// A row read as another term than the class's is verified as its own files show, and scored
/// by its own term's rubric (unless `--rubric` gave one): it says so.
fn note_other_terms(rows: &mut [Row], class: Option<&'static Term>) {
    let title = |t: Option<&Term>| t.map_or("the C++ course".to_string(), |t| t.title.to_string());
    for r in rows.iter_mut().filter(|r| r.found.is_some()) {
        if r.term.as_deref() != class.map(|t| t.name) {
            r.notes.push(format!(
                "read as {}, while most of the class is {}: verified and scored as {} (give --course to read every submission as one term)",
                title(r.term()),
                title(class),
                title(r.term())
            ));
        }
    }
}

/// The seed of the grading: `--seed`, else the previous grading's, else drawn from the clock
/// (at most 2^53 - 1, so that JSON keeps it exactly).
fn seed_of(args: &GradeArgs, previous: Option<&Class>) -> u64 {
    args.seed
        .or_else(|| previous.map(|p| p.seed))
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos() as u64)
                & ((1 << 53) - 1)
        })
}

/// Children run at once: `--jobs` or the cores, no more than there are submissions to run.
fn jobs_for(args: &GradeArgs, to_run: usize) -> usize {
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |j| j as usize,
    );
    jobs.min(to_run.max(1))
}

/// Lavapipe's rasterizer threads default to one a core in every child: with several children
/// at once, the cores are shared out instead.
fn share_cores(pending: &mut VecDeque<Pending>, jobs: usize) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let lavapipe_threads = (jobs > 1).then(|| (cores / jobs).max(1));
    for p in pending.iter_mut() {
        p.job.lavapipe_threads = lavapipe_threads;
    }
}

/// Every entry's row, from the previous grading where its content is unchanged, and the
/// submissions left to verify, each with the index of its row.
struct Plan<'a> {
    args: &'a GradeArgs,
    seed: u64,
    params: HashParams<'a>,
    previous: Option<&'a Class>,
    rows: Vec<Row>,
    pending: VecDeque<Pending>,
    /// Rows reused from the previous grading.
    unchanged: usize,
}

impl<'a> Plan<'a> {
    fn new(args: &'a GradeArgs, seed: u64, previous: Option<&'a Class>) -> Plan<'a> {
        Plan {
            args,
            seed,
            params: HashParams {
                seed,
                cases: args.cases,
                dialect: args.dialect.as_deref(),
                course: args.course.as_deref(),
                backend: backend_name(args.backend),
            },
            previous,
            rows: Vec::new(),
            pending: VecDeque::new(),
            unchanged: 0,
        }
    }

    /// The previous grading's row of `entry`, where it was made for `hash` and still holds: a
    /// timeout that was shorter than now could end differently, and a report deleted since is
    /// made again. None under `--force`.
    fn reuse(&self, entry: &str, hash: &str) -> Option<Row> {
        if self.args.force {
            return None;
        }
        let row = self
            .previous?
            .rows
            .iter()
            .find(|r| r.entry == entry && r.hash == hash)?;
        let short = row.status == "timed out" && row.timeout < self.args.timeout;
        let gone = row
            .report
            .as_ref()
            .is_some_and(|r| !self.args.output.join(r).exists());
        (!short && !gone).then(|| row.clone())
    }

    /// The row of an entry that is no submission, or whose shader files cannot be had.
    fn bad(&self, e: &Entry, problem: String) -> Row {
        let mut row = Row::not_graded(&e.name, &e.file_name, "bad input", problem.clone());
        row.hash = cache::of_problem(&problem, &self.params);
        row.timeout = self.args.timeout;
        row
    }

    /// Adds the row of `e`: reused, bad input, or to be graded.
    fn add(&mut self, e: &Entry) -> Result<()> {
        match e.kind {
            Kind::Other => {
                let row = self.bad(e, find::not_a_submission(&e.file_name));
                self.rows.push(row);
            }
            Kind::Folder => self.add_folder(e)?,
            Kind::Zip | Kind::TarGz | Kind::Tar => self.add_archive(e, &e.path, e.kind)?,
        }
        Ok(())
    }

    /// A folder: the shader files found in it, hashed; a folder that holds none but one
    /// archive (the student's zip in the student's folder) is that archive.
    fn add_folder(&mut self, e: &Entry) -> Result<()> {
        let root = &e.path;
        let found = find::find_shaders(root, self.course());
        if found.is_err() {
            if let [(archive, kind)] = find::archives_in(root).as_slice() {
                return self.add_archive(e, archive, *kind);
            }
        }
        match found {
            Err(problem) => {
                let row = self.bad(e, problem);
                if self.reuse(&e.file_name, &row.hash).is_some() {
                    self.unchanged += 1;
                }
                self.rows.push(row);
            }
            Ok(found) => {
                let term = found.term.as_ref().map(|(t, _)| *t);
                let hash = cache::of_shaders(&found.dir, &row::files_of(term), &self.params);
                if let Some(row) = self.reuse(&e.file_name, &hash) {
                    self.rows.push(row);
                    self.unchanged += 1;
                    return Ok(());
                }
                self.grade(e, where_found(root, &found), hash, &found);
            }
        }
        Ok(())
    }

    /// An archive (the entry, or the one archive in the entry's folder): hashed as a file,
    /// then unpacked under the output folder and the shader files found there.
    fn add_archive(&mut self, e: &Entry, archive: &Path, kind: Kind) -> Result<()> {
        let out = &self.args.output;
        let hash = cache::of_file(archive, &self.params);
        if let Some(row) = self.reuse(&e.file_name, &hash) {
            self.rows.push(row);
            self.unchanged += 1;
            return Ok(());
        }
        let dest = out.join("unpacked").join(&e.file_name);
        ensure_dir(&out.join("unpacked"))?;
        let course = self.course();
        let found =
            find::unpack(archive, kind, &dest).and_then(|()| find::find_shaders(&dest, course));
        match found {
            Err(problem) => {
                let mut row = self.bad(e, problem);
                row.hash = hash;
                self.rows.push(row);
            }
            Ok(found) => {
                let mut at = where_found(&dest, &found);
                if archive != e.path {
                    at = format!("{} in {at}", find::relative(&e.path, archive));
                }
                self.grade(e, at, hash, &found)
            }
        }
        Ok(())
    }

    /// The term `--course` names, if given (checked before planning).
    fn course(&self) -> Option<&'static Term> {
        course_of(self.args).ok().flatten()
    }

    /// Queues the files `found` for a child, with a row for its verdicts.
    fn grade(&mut self, e: &Entry, at: String, hash: String, found: &find::Shaders) {
        let args = self.args;
        let term = found.term.as_ref().map(|(t, _)| *t);
        let mut row = Row::not_graded_as(&e.name, &e.file_name, "graded", String::new(), term);
        row.found = Some(at);
        row.hash = hash;
        let timeout = Duration::from_secs(args.timeout);
        let mut job = job_for(
            args,
            self.seed,
            &args.output,
            &e.file_name,
            canonical(&found.dir),
            timeout,
        );
        job.course = term.map(|t| t.name.to_string()).or(args.course.clone());
        self.pending.push_back(Pending {
            index: self.rows.len(),
            job,
        });
        self.rows.push(row);
    }
}

/// Two entries of one student (`alice/` and `alice.zip`): each is graded, and each row says so.
fn note_same_student(rows: &mut [Row]) {
    for i in 0..rows.len() {
        let same: Vec<String> = rows
            .iter()
            .filter(|r| r.name == rows[i].name)
            .map(|r| r.entry.clone())
            .collect();
        // A row reused from the previous grading is told again, not twice.
        rows[i].notes = if same.len() > 1 {
            vec![format!(
                "{} entries for {}: {}; each is graded: choose which counts",
                same.len(),
                rows[i].name,
                same.join(" and ")
            )]
        } else {
            Vec::new()
        };
    }
}

/// Where a submission's shader files were found, for its row: the folder, and the note on a
/// choice made between identical copies.
fn where_found(root: &Path, found: &find::Shaders) -> String {
    let at = find::relative(root, &found.dir);
    match &found.note {
        Some(note) => format!("{at} ({note})"),
        None => at,
    }
}

/// Scores the rows, sorts them by name and writes the class report; `complete` once every
/// child has ended.
fn publish(out: &Path, class: &mut Class, rows: &[Row], complete: bool) -> Result<()> {
    let mut sorted: Vec<Row> = rows.to_vec();
    for r in &mut sorted {
        // A row of another term than the class's is scored by its own term's rubric, unless
        // `--rubric` gave one for every row.
        let own =
            (!class.rubric_given && r.found.is_some() && r.term != class.term).then(|| {
                match r.term() {
                    Some(t) => Rubric::of_term(t),
                    None => Rubric::course(),
                }
            });
        let rubric = own.as_ref().unwrap_or(&class.rubric);
        r.items = rubric.score(r);
        r.score = r.items.iter().map(|i| i.awarded).sum();
        r.max = rubric.total();
    }
    sorted.sort_by(|a, b| a.name.cmp(&b.name).then(a.entry.cmp(&b.entry)));
    class.summary = class_report::summary_line(&sorted, &class.rubric, class.term());
    class.rows = sorted;
    class.complete = complete;
    write_class(out, class)
}

/// What a worker sends back: the row's index, the job, how the child ended, its seconds.
type Ended = (usize, ChildJob, child::ChildEnd, f64);

/// The children: `jobs` workers, each taking the next submission until none is left, and
/// sending back how its child ended.
struct Children {
    rx: mpsc::Receiver<Ended>,
    running: Arc<AtomicUsize>,
    workers: Vec<std::thread::JoinHandle<()>>,
}

impl Children {
    fn start(pending: VecDeque<Pending>, jobs: usize) -> Children {
        let queue = Arc::new(Mutex::new(pending));
        let (tx, rx) = mpsc::channel::<Ended>();
        let running = Arc::new(AtomicUsize::new(0));
        let mut workers = Vec::new();
        for _ in 0..jobs {
            let queue = Arc::clone(&queue);
            let tx = tx.clone();
            let running = Arc::clone(&running);
            workers.push(std::thread::spawn(move || loop {
                let next = queue.lock().map(|mut q| q.pop_front()).unwrap_or(None);
                let Some(p) = next else { break };
                running.fetch_add(1, Ordering::SeqCst);
                let start = Instant::now();
                let end = child::run(&p.job);
                let secs = start.elapsed().as_secs_f64();
                running.fetch_sub(1, Ordering::SeqCst);
                if tx.send((p.index, p.job, end, secs)).is_err() {
                    break;
                }
            }));
        }
        Children {
            rx,
            running,
            workers,
        }
    }

    /// Fills each row as its child ends, says so (on the progress bar where there is one),
    /// and writes the class report again; returns once every worker is done.
    fn collect(
        self,
        args: &GradeArgs,
        class: &mut Class,
        rows: &mut [Row],
        to_run: usize,
        bar: Option<&indicatif::ProgressBar>,
    ) -> Result<()> {
        let (mut done, mut failed) = (0usize, 0usize);
        let message = |done: usize, failed: usize| {
            let run = self.running.load(Ordering::SeqCst);
            format!(
                "{run} running, {failed} failed to run, {} waiting",
                to_run.saturating_sub(done + run)
            )
        };
        loop {
            let (index, job, end, secs) = match self.rx.recv_timeout(Duration::from_millis(500)) {
                Ok(x) => x,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if let Some(b) = bar {
                        b.set_message(message(done, failed));
                    }
                    continue;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            };
            let row = &mut rows[index];
            record(args, row, end, &job, secs);
            done += 1;
            if row.status != "graded" {
                failed += 1;
            }
            let line = format!(
                "[{done}/{to_run}] {}: {} ({secs:.1} s)",
                row.name,
                outcome(row)
            );
            match bar {
                Some(b) => {
                    b.println(line);
                    b.set_position(done as u64);
                    b.set_message(message(done, failed));
                }
                None => eprintln!("{line}"),
            }
            publish(&args.output, class, rows, false)?;
        }
        for w in self.workers {
            let _ = w.join();
        }
        Ok(())
    }
}

/// Fills `row` from how its child ended, and links the submission's report where the child
/// wrote one, with the child's stderr kept beside it.
fn record(args: &GradeArgs, row: &mut Row, end: child::ChildEnd, job: &ChildJob, secs: f64) {
    let out = &args.output;
    let stderr = match &end {
        child::ChildEnd::Exited(_, _, e) | child::ChildEnd::Signal(_, e) => e.clone(),
        _ => String::new(),
    };
    child::fill_row(row, end, job);
    row.seconds = secs;
    row.timeout = args.timeout;
    let report_rel = format!("reports/{}/index.html", row.entry);
    if out.join(&report_rel).exists() {
        row.report = Some(report_rel);
        let _ = write_atomic(
            &out.join("reports").join(&row.entry).join("stderr.txt"),
            stderr.as_bytes(),
        );
    }
}

/// The class on stdout (a table, or JSON under `--json`), and on stderr how long it took and
/// where the class report is.
fn print_class(class: &Class, to_run: usize, elapsed: f64, args: &GradeArgs) -> Result<()> {
    if args.json {
        println!(
            "{}",
            serde_json::to_string(class).map_err(|e| Error::Usage(e.to_string()))?
        );
    } else {
        print_table(class);
    }
    // Entries that are not submissions (a bad archive, a stray file) are rows too, but were
    // not graded: counted apart, as the first line counted them.
    let not_submissions = class.graded.saturating_sub(to_run);
    eprintln!(
        "{to_run} graded{}, {} unchanged in {elapsed:.1} s{}; class report in {}",
        if not_submissions > 0 {
            format!(
                ", {not_submissions} {} not a submission",
                if not_submissions == 1 {
                    "entry"
                } else {
                    "entries"
                }
            )
        } else {
            String::new()
        },
        class.unchanged,
        if to_run > 1 {
            format!(" ({:.1} s a submission)", elapsed / to_run as f64)
        } else {
            String::new()
        },
        args.output.join("index.html").display()
    );
    Ok(())
}

fn job_for(
    args: &GradeArgs,
    seed: u64,
    out: &Path,
    entry: &str,
    shaders: PathBuf,
    timeout: Duration,
) -> ChildJob {
    ChildJob {
        shaders,
        report: canonical(&out.join("reports").join(entry)),
        seed,
        cases: args.cases,
        dialect: args.dialect.clone(),
        course: None,
        backend: backend_name(args.backend).into(),
        timeout,
        lavapipe_threads: None,
    }
}

/// The progress bar, only where stderr is a terminal.
fn progress_bar(total: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() || total == 0 {
        return None;
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{bar:30} {pos}/{len} done, {msg}; about {eta} left",
    ) {
        bar.set_style(style);
    }
    bar.set_message(format!("0 running, 0 failed to run, {total} waiting"));
    bar.enable_steady_tick(Duration::from_millis(500));
    Some(bar)
}

/// A row's outcome in a few words.
fn outcome(row: &Row) -> String {
    if let Some(p) = &row.problem {
        return format!("{}: {p}", row.status);
    }
    let failing: Vec<String> = row
        .files
        .iter()
        .filter(|f| f.verdict != "pass" && f.verdict != "not checked")
        .map(|f| format!("{} {}", f.file, f.verdict))
        .collect();
    if failing.is_empty() && row.files.iter().any(|f| f.verdict == "not checked") {
        "every file checked passes".into()
    } else if failing.is_empty() {
        "every file passes".into()
    } else {
        failing.join(", ")
    }
}

fn print_table(class: &Class) {
    println!("{}", class.summary);
    let width = class
        .rows
        .iter()
        .map(|r| r.name.chars().count())
        .max()
        .unwrap_or(4)
        .max(4);
    println!(
        "{:<width$}  {:>7}  {:<10}  {:>8}  files",
        "name", "score", "status", "time"
    );
    for r in &class.rows {
        println!(
            "{:<width$}  {:>7}  {:<10}  {:>6.1} s  {}",
            r.name,
            format!("{}/{}", r.score, r.max),
            r.status,
            r.seconds,
            outcome(r)
        );
        if r.problem.is_none() {
            for line in r.diagnosis_lines() {
                println!("    {line}");
            }
        }
        let listed = |by_hand: bool| -> Vec<String> {
            r.items
                .iter()
                .filter(|i| i.awarded < i.points && i.left_to_grader == by_hand)
                .map(|i| format!("{} ({})", i.name, i.points))
                .collect()
        };
        let (missed, by_hand) = (listed(false), listed(true));
        if !missed.is_empty() && r.problem.is_none() {
            println!("    not awarded: {}", missed.join("; "));
        }
        if !by_hand.is_empty() && r.problem.is_none() {
            println!("    left to the grader: {}", by_hand.join("; "));
        }
    }
}
