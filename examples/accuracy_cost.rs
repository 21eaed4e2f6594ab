//! What accuracy costs in time: the reference problems of `iksph::accuracy` (P-wave speed,
//! plane-strain modulus, plate period, intact UCS, Brazilian strength) at four resolutions and
//! with one knob at a time changed from the defaults (h/Δx, kernel, gradient correction,
//! Courant number, platen speed, fracture coupling). Each run records its error against the
//! closed-form reference and its wall time.
//!
//! Prints a table per problem with the observed convergence orders; with `--write-docs` writes
//! docs/accuracy-cost.md and docs/img/accuracy_<problem>.png (error against wall time, log-log,
//! the Pareto front marked). `--quick` runs the small sweep that `tests/it/accuracy.rs` checks
//! (≈ 30 s); the full sweep takes ≈ 15 min on 2 cores.
//!
//! Run: `cargo run --release --example accuracy_cost -- [--quick] [--write-docs]`
use iksph::accuracy::{Problem, Row, orders, pareto, sweep};
use iksph::report::{Axis, Series, plot};
use std::fmt::Write;

fn knob_text(r: &Row) -> String {
    let k = &r.knobs;
    match r.varies {
        "resolution" => format!("Δx {:.3} mm", k.dx * 1e3),
        "h/dx" => format!("h/Δx {}", k.h_over_dx),
        "kernel" => format!("{:?}, h/Δx {}", k.kernel, k.h_over_dx),
        "correction" => format!("correction {}", if k.correction { "on" } else { "off" }),
        "courant" => format!("Courant {}", k.courant),
        "platen speed" => format!("platen speed ×{}", k.rate),
        "coupling" => format!("{:?}", k.coupling),
        v => v.to_string(),
    }
}

/// What accuracy costs: the reference problems swept over the numerical knobs.
#[derive(clap::Parser)]
struct Flags {
    /// Two resolutions and a few knob values (what the CI test runs).
    #[arg(long)]
    quick: bool,
    /// Rewrite docs/accuracy-cost.md and its pictures.
    #[arg(long)]
    write_docs: bool,
}

fn main() {
    let Flags { quick, write_docs } = <Flags as clap::Parser>::parse();
    println!("| problem | knob | particles | steps | value | reference | error % | seconds |");
    println!("|---|---|---|---|---|---|---|---|");
    let rows = sweep(quick, |r| {
        let o = &r.outcome;
        println!(
            "| {} | {} | {} | {} | {:.5e} | {:.5e} | {:.2} | {:.2} |",
            r.problem.name(),
            knob_text(r),
            o.particles,
            o.steps,
            o.value,
            o.reference,
            100.0 * o.error,
            o.seconds
        );
    })
    .expect("every reference run completes");
    let mut doc = String::new();
    let _ = writeln!(
        doc,
        "# What accuracy costs\n\nMeasured by `cargo run --release --example accuracy_cost -- --write-docs` on this 2-core machine (2 threads, {}; 2026-12-18). Each problem runs at four resolutions with the library defaults (cubic spline, h = 1.2 Δx, no gradient correction, Courant 0.3, the specimens' platen speed, stress degradation), then with one knob changed at the middle resolution. Error = |value/reference − 1|; seconds = wall time of the whole run. Compare times as ratios within one run (this machine varies by ±15 %).\n",
        if quick { "quick sweep" } else { "full sweep" }
    );
    for p in Problem::ALL {
        let mine: Vec<Row> = rows.iter().filter(|r| r.problem == p).copied().collect();
        let res: Vec<Row> = mine
            .iter()
            .filter(|r| r.varies == "resolution")
            .copied()
            .collect();
        let ord = orders(&res);
        let front = pareto(&mine);
        let _ = writeln!(doc, "## {}\n", p.name());
        let _ = writeln!(
            doc,
            "| knob | particles | L/Δx | value | reference | error | seconds | E_kin/E_strain to peak | Pareto |\n|---|---|---|---|---|---|---|---|---|"
        );
        for (i, r) in mine.iter().enumerate() {
            let o = &r.outcome;
            let _ = writeln!(
                doc,
                "| {} | {} | {:.0} | {:.5e} | {:.5e} | {:.2} % | {:.2} | {} | {} |",
                knob_text(r),
                o.particles,
                p.length() / r.knobs.dx,
                o.value,
                o.reference,
                100.0 * o.error,
                o.seconds,
                o.kinetic_ratio
                    .map_or("–".to_string(), |k| format!("{k:.3}")),
                if front.contains(&i) { "✓" } else { "" }
            );
        }
        let _ = writeln!(
            doc,
            "\nObserved order of the error in Δx between successive resolutions: {}.\n",
            ord.iter()
                .map(|o| format!("{o:.2}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        println!(
            "{}: convergence orders {:?}",
            p.name(),
            ord.iter()
                .map(|o| (o * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
        if write_docs {
            let pts = |f: &dyn Fn(usize, &Row) -> bool| -> Vec<(f64, f64)> {
                mine.iter()
                    .enumerate()
                    .filter(|(i, r)| f(*i, r))
                    .map(|(_, r)| (r.outcome.seconds, 100.0 * r.outcome.error.max(1e-6)))
                    .collect()
            };
            let series = [
                Series {
                    label: "resolution".into(),
                    points: pts(&|_, r| r.varies == "resolution"),
                    colour: [20, 60, 200],
                    markers: true,
                },
                Series {
                    label: "other knobs".into(),
                    points: pts(&|_, r| r.varies != "resolution"),
                    colour: [120, 120, 120],
                    markers: true,
                },
                Series {
                    label: "Pareto front".into(),
                    points: {
                        let mut v = pts(&|i, _| front.contains(&i));
                        v.sort_by(|a, b| a.0.total_cmp(&b.0));
                        v
                    },
                    colour: [215, 30, 30],
                    markers: false,
                },
            ];
            let name = format!("img/accuracy_{:?}.png", p).to_lowercase();
            plot(
                &series,
                &format!("{}: error against wall time", p.name()),
                "wall time s",
                "error %",
                (Axis::Log, Axis::Log),
                (800, 560),
            )
            .save(std::path::Path::new("docs").join(&name).as_path())
            .expect("write the plot");
            let _ = writeln!(doc, "![{}]({name})\n", p.name());
        }
    }
    let _ = writeln!(doc, "{}", include_str!("accuracy_cost_defaults.md"));
    if write_docs {
        iksph::files::write_atomic(
            std::path::Path::new("docs/accuracy-cost.md"),
            doc.as_bytes(),
        )
        .expect("write docs/accuracy-cost.md");
        println!("wrote docs/accuracy-cost.md");
    }
}
