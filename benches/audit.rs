//! Audit benchmark: the full audit of every curve in `road-samples/` × the built-in classes
//! (`classes::ids()`, articulated ones are not audited) × `dry`, `wet` × both directions of
//! travel, with each configuration side by side in one process, interleaved road by road
//! (the machine's speed drifts between sessions and within one, so the ratio is the figure
//! to compare). The configurations: the default (`staged` search, RK4), the `reference`
//! search, and the default search with the `ros2` integrator:
//!
//! - core-ms per cell: the process's CPU time (user + system, `/proc/self/stat`) of the
//!   audit on a one-thread rayon pool, so a machine shared with other work does not count
//!   against it (its wall time is printed beside it);
//! - runs per cell and ms per run (every closed-loop run, the consistency run included);
//! - 2-core efficiency: one-thread CPU time / (2 × wall time on a two-thread pool), and the
//!   CPU time the two-thread pool spent over the one-thread one (the load average is
//!   printed: on a busy machine the wall time, not the audit, loses the efficiency);
//! - the cells whose recommended speed or governing criterion differs from the default's;
//! - the projection to 10⁵ curves × 5 classes × 2 conditions × 2 directions, core-hours.
//!
//! Then a criterion benchmark of one audit cell (G31 × `suv` × `dry`) per configuration.
//!
//! `cargo bench --bench audit` (env `AUDIT_BENCH_TWO_THREADS=0` skips the two-thread runs).

use std::sync::atomic::AtomicBool;
use std::time::Instant;

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dvres::audit::{
    audit_cell, run_audit, AuditIntegrator, AuditOptions, AuditPlan, AuditReport, Condition,
    Progress, SearchStrategy,
};
use dvres::road::{import, Road};
use dvres::vehicle::classes;

/// Cells of the network the projection is for: 10⁵ curves × 5 classes × 2 conditions × 2
/// directions.
const NETWORK_CELLS: f64 = 1e5 * 5.0 * 2.0 * 2.0;
/// A configuration of the audit: its name and options.
struct Config {
    name: &'static str,
    options: AuditOptions,
}

/// The configurations compared, the default first.
fn configs() -> [Config; 3] {
    let default = AuditOptions::default();
    [
        Config {
            name: "default (staged, rk4)",
            options: default,
        },
        Config {
            name: "reference search",
            options: AuditOptions {
                search: SearchStrategy::Reference,
                ..default
            },
        },
        Config {
            name: "ros2 integrator",
            options: AuditOptions {
                integrator: AuditIntegrator::Ros2,
                ..default
            },
        },
    ]
}

fn samples() -> Vec<(String, Road)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/road-samples");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect())
        .unwrap_or_default();
    files.sort();
    files
        .into_iter()
        .filter_map(|p| {
            let bytes = std::fs::read(&p).ok()?;
            let road = import(&bytes, None).ok()?.road;
            Some((p.file_name()?.to_string_lossy().into_owned(), road))
        })
        .collect()
}

fn plan(options: AuditOptions) -> AuditPlan {
    AuditPlan {
        directions: dvres::road::TravelDirection::both(),
        vehicles: classes::ids()
            .iter()
            .filter_map(|id| classes::builtin(id))
            .map(Into::into)
            .collect(),
        conditions: vec![Condition::Dry, Condition::Wet],
        options,
    }
}

/// Clock ticks per second of `/proc/self/stat` (USER_HZ, 100 on Linux).
const USER_HZ: f64 = 100.0;

/// CPU time of this process so far (user + system, all threads, exited ones included), s;
/// 0 where `/proc` is not there.
fn process_cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (in parentheses): utime and stime are the 12th and 13th.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let fields: Vec<f64> = rest
        .split_whitespace()
        .map(|f| f.parse().unwrap_or(0.0))
        .collect();
    fields
        .get(11)
        .zip(fields.get(12))
        .map_or(0.0, |(u, s)| (u + s) / USER_HZ)
}

/// One full audit of the samples: reports per road, total runs, cells, wall and CPU seconds.
#[derive(Default)]
struct FullAudit {
    reports: Vec<(String, AuditReport)>,
    runs: u64,
    cells: u64,
    secs: f64,
    cpu_s: f64,
}

fn full_audit(roads: &[(String, Road)], options: AuditOptions, threads: usize) -> FullAudit {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a rayon pool");
    let plan = plan(options);
    let (t0, cpu0) = (Instant::now(), process_cpu_s());
    let mut out = FullAudit {
        reports: Vec::new(),
        runs: 0,
        cells: 0,
        secs: 0.0,
        cpu_s: 0.0,
    };
    for (name, road) in roads {
        let last = std::sync::Mutex::new(Progress::default());
        let progress = |p: Progress| {
            if let Ok(mut l) = last.lock() {
                *l = p;
            }
        };
        let result = pool.install(|| run_audit(road, &plan, &progress, &AtomicBool::new(false)));
        match result {
            Ok(report) => {
                out.runs += last.lock().map(|p| p.done).unwrap_or(0);
                out.cells += report
                    .curves
                    .iter()
                    .map(|c| c.results.len() as u64)
                    .sum::<u64>();
                out.reports.push((name.clone(), report));
            }
            Err(e) => println!("{name}: {e}"),
        }
    }
    out.secs = t0.elapsed().as_secs_f64();
    out.cpu_s = process_cpu_s() - cpu0;
    out
}

/// Cells whose recommendation or governing criterion differs from the default's.
fn differences(reference: &FullAudit, other: &FullAudit) -> Vec<String> {
    let mut out = Vec::new();
    for ((name, a), (_, b)) in reference.reports.iter().zip(&other.reports) {
        for (ca, cb) in a.curves.iter().zip(&b.curves) {
            for (ra, rb) in ca.results.iter().zip(&cb.results) {
                if ra.recommended_speed_kmh != rb.recommended_speed_kmh
                    || ra.governing_criterion != rb.governing_criterion
                {
                    out.push(format!(
                        "{name} curve {} {} {} {:?}: {} {:?} vs {} {:?} (limits {:?} vs {:?})",
                        ca.curve.curve_no,
                        ra.vehicle,
                        ra.condition,
                        ra.direction_of_travel,
                        ra.recommended_speed_kmh,
                        ra.governing_criterion,
                        rb.recommended_speed_kmh,
                        rb.governing_criterion,
                        ra.limits,
                        rb.limits
                    ));
                }
            }
        }
    }
    out
}

impl FullAudit {
    /// Adds `other`'s reports, runs, cells and times to this one's.
    fn absorb(&mut self, other: FullAudit) {
        self.reports.extend(other.reports);
        self.runs += other.runs;
        self.cells += other.cells;
        self.secs += other.secs;
        self.cpu_s += other.cpu_s;
    }
}

/// Every configuration's full audit on `threads` threads, interleaved road by road (the
/// order of the configurations alternating from one road to the next), so a drift of the
/// machine's speed during the bench weighs on each alike.
fn interleaved(roads: &[(String, Road)], configs: &[Config], threads: usize) -> Vec<FullAudit> {
    let mut out: Vec<FullAudit> = configs.iter().map(|_| FullAudit::default()).collect();
    for (i, road) in roads.iter().enumerate() {
        for j in 0..configs.len() {
            let k = if i % 2 == 0 { j } else { configs.len() - 1 - j };
            out[k].absorb(full_audit(
                std::slice::from_ref(road),
                configs[k].options,
                threads,
            ));
        }
    }
    out
}

fn side_by_side() {
    let roads = samples();
    let configs = configs();
    let two_threads = !matches!(std::env::var("AUDIT_BENCH_TWO_THREADS").as_deref(), Ok("0"));
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let one = interleaved(&roads, &configs, 1);
    let two = two_threads.then(|| interleaved(&roads, &configs, 2));
    for (k, (config, a)) in configs.iter().zip(&one).enumerate() {
        let cells = a.cells.max(1) as f64;
        let core_ms = 1e3 * a.cpu_s / cells;
        let efficiency = two.as_ref().map(|two| {
            let b = &two[k];
            format!(
                "{:.0} % (2-thread wall {:.1} s, CPU {:.2} x the 1-thread CPU)",
                100.0 * a.cpu_s / (2.0 * b.secs),
                b.secs,
                b.cpu_s / a.cpu_s.max(1e-9)
            )
        });
        println!(
            "{}: {} cells, {} runs, 1 thread {:.1} s CPU ({:.1} s wall, load {}): \
             {core_ms:.1} core-ms/cell, {:.2} runs/cell, {:.2} ms/run; 2-core efficiency {}; \
             10^5 curves x 5 x 2 x 2: {:.1} core-hours",
            config.name,
            a.cells,
            a.runs,
            a.cpu_s,
            a.secs,
            load.split_whitespace()
                .take(3)
                .collect::<Vec<_>>()
                .join(" "),
            a.runs as f64 / cells,
            1e3 * a.cpu_s / (a.runs.max(1) as f64),
            efficiency.unwrap_or_else(|| "not measured".into()),
            core_ms * NETWORK_CELLS / 3.6e6,
        );
    }
    let (default, others) = one.split_first().expect("configurations");
    for (config, other) in configs[1..].iter().zip(others) {
        println!(
            "ratio {} / {}: {:.2} x core time, {:.2} x runs",
            config.name,
            configs[0].name,
            other.cpu_s / default.cpu_s.max(1e-9),
            other.runs as f64 / default.runs.max(1) as f64
        );
        let diff = differences(default, other);
        println!(
            "cells whose recommendation or governing criterion differs from the default: {}",
            diff.len()
        );
        for d in diff {
            println!("  {d}");
        }
    }
}

fn bench_cell(c: &mut Criterion) {
    side_by_side();
    let Some((_, road)) = samples().into_iter().find(|(n, _)| n == "g31.json") else {
        return;
    };
    let suv = classes::builtin("suv").expect("suv");
    let curve = road.curves()[0].clone();
    let mut group = c.benchmark_group("audit");
    group.sample_size(10);
    for config in configs() {
        let options = config.options;
        let name = config.name.split_whitespace().next().unwrap_or("config");
        group.bench_function(format!("g31_suv_dry_cell_{name}"), |b| {
            b.iter(|| {
                audit_cell(
                    &road,
                    &curve,
                    &suv,
                    Condition::Dry,
                    &options,
                    &|| {},
                    &AtomicBool::new(false),
                )
                .map(|r| black_box(r.recommended_speed_kmh))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_cell);
criterion_main!(benches);
