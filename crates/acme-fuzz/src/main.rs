//! The fuzz driver.
//!
//! ```text
//! acme-fuzz run [--target NAME|all] [--inputs N] [--from I] [--seed S] [--jobs J]
//!               [--time-limit SECONDS] [--memory-limit MIB] [--budget MIB] [--show K]
//! acme-fuzz replay TARGET INDEX [--seed S] [--budget MIB]
//! ```
//!
//! `run` starts `--jobs` worker processes per target, each under `ulimit -v` of
//! `--memory-limit` (default 1024 MiB) and watched by a per-input timer of `--time-limit`
//! (default 1 s) of the worker's CPU time. Wall time at ten times the limit backs it up: a
//! worker that spent that time neither running nor waiting for a core was asleep (a deadlock)
//! and is stopped there; one that was mostly waiting for a core (starved by a loaded machine,
//! read from the kernel's run-queue wait) is given up to a hundred times the limit. A worker
//! runs a range of inputs and reports each before and after; a panic is caught in the worker,
//! an abort (a signal: out of memory, stack overflow) or a hang (the timer ran out, the worker
//! is killed) is seen by the driver, which records the input and restarts the worker after it.
//! An input stopped by the wall clock alone (its CPU time within the limit) is run once more
//! in a fresh worker before it counts as a hang. Exit status 1 when any input panicked,
//! aborted or hung.
//! Input `i` of a target depends only on the seed, the target and `i`, so `--from I` runs
//! inputs `I..I+N` and a long count can be made in ranges (the same inputs as one run).
//! `replay` runs one input in this process, for a debugger.

use std::collections::{BTreeMap, VecDeque};
use std::io::{BufRead, BufReader, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::process::{Child, Command, ExitCode, Stdio};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use acme_fuzz::{FUZZ_BUDGET_BYTES, Source, TARGETS, alloc, input_seed};
use acme_shape::MemoryBudget;

#[global_allocator]
static ALLOC: alloc::Counting = alloc::Counting;

struct Config {
    targets: Vec<usize>,
    inputs: u64,
    from: u64,
    seed: u64,
    jobs: u64,
    time_limit: Duration,
    memory_limit_mib: u64,
    budget: u64,
    show: usize,
}

fn usage() -> ! {
    eprintln!(
        "usage: acme-fuzz run [--target NAME|all] [--inputs N] [--from I] [--seed S] [--jobs J] \
         [--time-limit SECONDS] [--memory-limit MIB] [--budget MIB] [--show K]\n       \
         acme-fuzz replay TARGET INDEX [--seed S] [--budget MIB]\n       targets: {}",
        TARGETS.map(|t| t.0).join(", ")
    );
    std::process::exit(2)
}

fn target_index(name: &str) -> usize {
    TARGETS
        .iter()
        .position(|t| t.0 == name)
        .unwrap_or_else(|| usage())
}

fn parse<T: std::str::FromStr>(v: Option<String>) -> T {
    v.and_then(|s| s.parse().ok()).unwrap_or_else(|| usage())
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    match args.next().as_deref() {
        Some("run") => {
            let mut c = Config {
                targets: (0..TARGETS.len()).collect(),
                inputs: 10_000,
                from: 0,
                seed: 1,
                jobs: std::thread::available_parallelism().map_or(1, |n| n.get() as u64),
                time_limit: Duration::from_secs(1),
                memory_limit_mib: 1024,
                budget: FUZZ_BUDGET_BYTES,
                show: 5,
            };
            while let Some(flag) = args.next() {
                match flag.as_str() {
                    "--target" => {
                        let name: String = parse(args.next());
                        if name != "all" {
                            c.targets = name.split(',').map(target_index).collect();
                        }
                    }
                    "--inputs" => c.inputs = parse(args.next()),
                    "--from" => c.from = parse(args.next()),
                    "--seed" => c.seed = parse(args.next()),
                    "--jobs" => c.jobs = parse::<u64>(args.next()).max(1),
                    "--time-limit" => {
                        c.time_limit = Duration::from_secs_f64(parse(args.next()));
                    }
                    "--memory-limit" => c.memory_limit_mib = parse(args.next()),
                    "--budget" => c.budget = parse::<u64>(args.next()) << 20,
                    "--show" => c.show = parse(args.next()),
                    _ => usage(),
                }
            }
            run(&c)
        }
        Some("worker") => {
            let target: usize = parse(args.next());
            let seed: u64 = parse(args.next());
            let from: u64 = parse(args.next());
            let to: u64 = parse(args.next());
            let budget: u64 = parse(args.next());
            worker(target, seed, from, to, budget);
            ExitCode::SUCCESS
        }
        Some("replay") => {
            let target = target_index(&parse::<String>(args.next()));
            let index: u64 = parse(args.next());
            let (mut seed, mut budget) = (1, FUZZ_BUDGET_BYTES);
            while let Some(flag) = args.next() {
                match flag.as_str() {
                    "--seed" => seed = parse(args.next()),
                    "--budget" => budget = parse::<u64>(args.next()) << 20,
                    _ => usage(),
                }
            }
            MemoryBudget::set_global(Some(MemoryBudget::from_bytes(budget)));
            alloc::VERBOSE.store(true, std::sync::atomic::Ordering::Relaxed);
            let mut src = Source::from_seed(input_seed(seed, target, index));
            let start = Instant::now();
            let r = (TARGETS[target].1)(&mut src);
            println!(
                "{} input {index}: {r:?} in {:.3} s",
                TARGETS[target].0,
                start.elapsed().as_secs_f64()
            );
            ExitCode::SUCCESS
        }
        _ => usage(),
    }
}

thread_local! {
    static PANIC: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

/// Runs inputs `from..to` of `target`, reporting each on stdout: `S i` before, `D i kind peak
/// micros detail` after (kind ok, err or panic; peak the most bytes one request used).
fn worker(target: usize, seed: u64, from: u64, to: u64, budget: u64) {
    MemoryBudget::set_global(Some(MemoryBudget::from_bytes(budget)));
    std::panic::set_hook(Box::new(|info| {
        let msg = match info.payload().downcast_ref::<&str>() {
            Some(s) => (*s).to_owned(),
            None => info
                .payload()
                .downcast_ref::<String>()
                .cloned()
                .unwrap_or_default(),
        };
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        PANIC.with(|p| *p.borrow_mut() = format!("{msg}{at}"));
    }));
    let run = TARGETS[target].1;
    let mut out = std::io::stdout().lock();
    for i in from..to {
        let _ = writeln!(out, "S {i}");
        let _ = out.flush();
        let base = alloc::restart_peak();
        alloc::take_request_max();
        let start = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(|| {
            run(&mut Source::from_seed(input_seed(seed, target, i)))
        }));
        let micros = start.elapsed().as_micros();
        let _ = alloc::peak().saturating_sub(base);
        // The most one request used: what the budget bounds.
        let peak = alloc::take_request_max();
        let (kind, detail) = match r {
            Ok(Ok(())) => ("ok", String::new()),
            Ok(Err(v)) => ("err", v),
            Err(_) => ("panic", PANIC.with(|p| p.borrow().replace('\n', " "))),
        };
        let _ = writeln!(out, "D {i} {kind} {peak} {micros} {detail}");
        let _ = out.flush();
    }
}

#[derive(Default)]
struct Stats {
    inputs: u64,
    ok: u64,
    errors: BTreeMap<String, u64>,
    panics: Vec<(u64, String)>,
    aborts: Vec<(u64, String)>,
    hangs: Vec<u64>,
    over_budget: Vec<(u64, usize)>,
    peak: (usize, u64),
    slowest: (u128, u64),
    /// Inputs run again after only the wall clock stopped them (a starved worker).
    retried: u64,
}

impl Stats {
    fn merge(&mut self, o: Stats) {
        self.inputs += o.inputs;
        self.ok += o.ok;
        for (k, v) in o.errors {
            *self.errors.entry(k).or_default() += v;
        }
        self.panics.extend(o.panics);
        self.aborts.extend(o.aborts);
        self.hangs.extend(o.hangs);
        self.over_budget.extend(o.over_budget);
        self.peak = self.peak.max(o.peak);
        self.slowest = self.slowest.max(o.slowest);
        self.retried += o.retried;
    }

    fn failures(&self) -> usize {
        self.panics.len() + self.aborts.len() + self.hangs.len()
    }
}

fn spawn(c: &Config, target: usize, from: u64, to: u64) -> std::io::Result<Child> {
    let exe = std::env::current_exe()?;
    Command::new("sh")
        .arg("-c")
        .arg("ulimit -v \"$1\" || exit 97; shift; exec \"$@\"")
        .arg("sh")
        .arg((c.memory_limit_mib * 1024).to_string())
        .arg(exe)
        .args(["worker", &target.to_string(), &c.seed.to_string()])
        .args([from.to_string(), to.to_string(), c.budget.to_string()])
        .env("RUST_BACKTRACE", "0")
        .env("MALLOC_ARENA_MAX", "2")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
}

/// Runs inputs `from..to` of `target` in workers, restarting after each abort or hang.
fn run_range(c: &Config, target: usize, from: u64, to: u64) -> Stats {
    let mut stats = Stats::default();
    let mut next = from;
    // The last input retried after a wall-clock stop (see the timeout below).
    let mut retried: Option<u64> = None;
    while next < to {
        let mut child = match spawn(c, target, next, to) {
            Ok(child) => child,
            Err(e) => {
                eprintln!("cannot start a worker: {e}");
                std::process::exit(2);
            }
        };
        let (tx, rx) = mpsc::channel();
        let stdout = child.stdout.take().expect("piped stdout");
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        let tail: Arc<Mutex<VecDeque<String>>> = Arc::default();
        let stderr = child.stderr.take().expect("piped stderr");
        let t = Arc::clone(&tail);
        let errs = std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                let mut t = t.lock().expect("tail lock");
                t.push_back(line);
                if t.len() > 4 {
                    t.pop_front();
                }
            }
        });
        let pid = child.id();
        // The input running: its index, when it started, and the worker's CPU time then.
        let mut running: Option<(u64, Instant, Option<u64>)> = None;
        // The worker's run-queue wait when the input started.
        let mut running_wait: Option<Duration> = None;
        // Between inputs (and at start-up) a worker that says nothing for 30 s is stuck.
        let mut last_line = Instant::now();
        loop {
            let wait = if running.is_some() {
                Duration::from_millis(50).min(c.time_limit)
            } else {
                Duration::from_secs(30).saturating_sub(last_line.elapsed())
            };
            match rx.recv_timeout(wait) {
                Ok(line) => {
                    last_line = Instant::now();
                    let mut parts = line.splitn(6, ' ');
                    let tag = parts.next().unwrap_or("");
                    let i: u64 = parts.next().and_then(|s| s.parse().ok()).unwrap_or(next);
                    if tag == "S" {
                        running = Some((i, Instant::now(), cpu_ticks(pid)));
                        running_wait = run_queue_wait(pid);
                        continue;
                    }
                    running = None;
                    next = i + 1;
                    stats.inputs += 1;
                    let kind = parts.next().unwrap_or("");
                    let peak: usize = parts.next().and_then(|s| s.parse().ok()).unwrap_or(0);
                    let micros: u128 = parts.next().and_then(|s| s.parse().ok()).unwrap_or(0);
                    let detail = parts.next().unwrap_or("").to_owned();
                    match kind {
                        "ok" => stats.ok += 1,
                        "err" => *stats.errors.entry(detail).or_default() += 1,
                        _ => stats.panics.push((i, detail)),
                    }
                    if peak as u64 > c.budget {
                        stats.over_budget.push((i, peak));
                    }
                    stats.peak = stats.peak.max((peak, i));
                    stats.slowest = stats.slowest.max((micros, i));
                }
                Err(RecvTimeoutError::Timeout) => {
                    // Whether only the wall clock stopped the input (its CPU time was within
                    // the limit): a worker starved by a loaded machine, not a slow input.
                    let mut wall_only = false;
                    if let Some((_, since, cpu0)) = running {
                        // The worker's own CPU time decides (a loaded machine does not turn a
                        // slow input into a hang); ten times the limit in wall time backs it.
                        let cpu = cpu0
                            .zip(cpu_ticks(pid))
                            .map(|(a, b)| Duration::from_millis(10 * b.saturating_sub(a)));
                        let cpu_over = match cpu {
                            Some(cpu) => cpu > c.time_limit,
                            None => since.elapsed() > c.time_limit,
                        };
                        let wall = since.elapsed();
                        let mut over = cpu_over || wall > 10 * c.time_limit;
                        // Past the back-up, a worker that spent most of that time ready to
                        // run but waiting for a core (the kernel's run-queue wait,
                        // /proc/PID/task/*/schedstat) is starved, not stuck: it is given up
                        // to a hundred times the limit. One that neither ran nor waited
                        // for a core was asleep (a deadlock) or stopped: it is stopped now
                        // (and retried once, below).
                        if over
                            && !cpu_over
                            && wall < 100 * c.time_limit
                            && let (Some(w0), Some(w1)) = (running_wait, run_queue_wait(pid))
                            && w1.saturating_sub(w0) + cpu.unwrap_or_default() >= wall / 2
                        {
                            over = false;
                        }
                        if !over {
                            continue;
                        }
                        wall_only = !cpu_over;
                    }
                    let _ = child.kill();
                    let _ = child.wait();
                    match running {
                        // Once per input, a wall-clock stop is retried in a fresh worker
                        // (session 8: 101 such stops of a starved worker in a 10⁶ run, each
                        // replaying in under 0.5 s); a second one counts as a hang.
                        Some((i, _, _)) if wall_only && retried != Some(i) => {
                            retried = Some(i);
                            stats.retried += 1;
                            next = i;
                        }
                        Some((i, _, _)) => {
                            stats.inputs += 1;
                            stats.hangs.push(i);
                            next = i + 1;
                        }
                        None => {
                            eprintln!("worker for inputs {next}.. is silent; giving up on them");
                            next = to;
                        }
                    }
                    break;
                }
                Err(RecvTimeoutError::Disconnected) => {
                    let status = child.wait();
                    let _ = errs.join();
                    if let Some((i, _, _)) = running {
                        let tail = tail.lock().expect("tail lock");
                        let why = format!(
                            "{}; {}",
                            status.map_or_else(|e| e.to_string(), |s| s.to_string()),
                            tail.iter().cloned().collect::<Vec<_>>().join(" | ")
                        );
                        stats.inputs += 1;
                        stats.aborts.push((i, why));
                        next = i + 1;
                    } else if next < to {
                        eprintln!("worker for inputs {next}.. ended early; giving up on them");
                        next = to;
                    }
                    break;
                }
            }
        }
    }
    stats
}

/// The time the threads of process `pid` have spent ready to run but waiting for a core
/// (the second field of /proc/PID/task/TID/schedstat, in nanoseconds), summed; `None` where
/// that cannot be read (a kernel without schedstats).
fn run_queue_wait(pid: u32) -> Option<Duration> {
    let mut total = 0u64;
    for task in std::fs::read_dir(format!("/proc/{pid}/task")).ok()? {
        let path = task.ok()?.path().join("schedstat");
        // A thread that ended between the listing and the read is skipped.
        let Ok(text) = std::fs::read_to_string(path) else {
            continue;
        };
        total += text.split_whitespace().nth(1)?.parse::<u64>().ok()?;
    }
    Some(Duration::from_nanos(total))
}

/// User plus system CPU time of process `pid` in clock ticks (1/100 s on Linux), from
/// /proc/PID/stat; `None` where that cannot be read.
fn cpu_ticks(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the command name (which may hold spaces) in parentheses.
    let rest = &stat[stat.rfind(')')? + 1..];
    let mut f = rest.split_whitespace().skip(11);
    let user: u64 = f.next()?.parse().ok()?;
    let system: u64 = f.next()?.parse().ok()?;
    Some(user + system)
}

fn run(c: &Config) -> ExitCode {
    println!(
        "acme-fuzz: seed {}, {} inputs per target from input {}, {} jobs, {:.1} s and {} MiB per input, \
         budget {} MiB",
        c.seed,
        c.inputs,
        c.from,
        c.jobs,
        c.time_limit.as_secs_f64(),
        c.memory_limit_mib,
        c.budget >> 20
    );
    let mut failed = 0;
    let mut totals = (0u64, 0u64, 0u64, 0usize, 0usize, 0usize);
    for &t in &c.targets {
        let start = Instant::now();
        let chunk = c.inputs.div_ceil(c.jobs);
        let stats = std::thread::scope(|s| {
            let handles: Vec<_> = (0..c.jobs)
                .map(|j| (j * chunk, ((j + 1) * chunk).min(c.inputs)))
                .filter(|(a, b)| a < b)
                .map(|(a, b)| {
                    s.spawn(move || {
                        run_range(c, t, c.from.saturating_add(a), c.from.saturating_add(b))
                    })
                })
                .collect();
            let mut all = Stats::default();
            for h in handles {
                all.merge(h.join().expect("a job thread"));
            }
            all
        });
        let typed: u64 = stats.errors.values().sum();
        println!(
            "{:<14} {} inputs in {:.1} s: ok {}, typed errors {}, panics {}, aborts {}, hangs {}; \
             peak {:.1} MiB (input {}), above the budget {}, slowest {:.3} s (input {}); \
             retried after a wall-clock stop {}",
            TARGETS[t].0,
            stats.inputs,
            start.elapsed().as_secs_f64(),
            stats.ok,
            typed,
            stats.panics.len(),
            stats.aborts.len(),
            stats.hangs.len(),
            stats.peak.0 as f64 / (1 << 20) as f64,
            stats.peak.1,
            stats.over_budget.len(),
            stats.slowest.0 as f64 * 1e-6,
            stats.slowest.1,
            stats.retried,
        );
        let mut common: Vec<_> = stats.errors.iter().collect();
        common.sort_by(|a, b| b.1.cmp(a.1));
        let list: Vec<String> = common
            .iter()
            .take(8)
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        if !list.is_empty() {
            println!("{:<14} errors: {}", "", list.join(", "));
        }
        let replay = |i: u64| format!("acme-fuzz replay {} {i} --seed {}", TARGETS[t].0, c.seed);
        for (i, msg) in stats.panics.iter().take(c.show) {
            println!("  PANIC {}: {msg}", replay(*i));
        }
        for (i, msg) in stats.aborts.iter().take(c.show) {
            println!("  ABORT {}: {msg}", replay(*i));
        }
        for i in stats.hangs.iter().take(c.show) {
            println!("  HANG  {}", replay(*i));
        }
        for (i, peak) in stats.over_budget.iter().take(c.show) {
            println!("  ABOVE BUDGET ({peak} bytes) {}", replay(*i));
        }
        failed += stats.failures();
        totals.0 += stats.inputs;
        totals.1 += stats.ok;
        totals.2 += typed;
        totals.3 += stats.panics.len();
        totals.4 += stats.aborts.len();
        totals.5 += stats.hangs.len();
    }
    println!(
        "total: {} inputs, ok {}, typed errors {}, panics {}, aborts {}, hangs {}",
        totals.0, totals.1, totals.2, totals.3, totals.4, totals.5
    );
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
