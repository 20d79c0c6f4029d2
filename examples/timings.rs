//! Wall time, Newton iterations and error of each scene (speed is shown here, never in tests).
//! `cargo run --release --example timings`
use dualfem::exact;
use dualfem::scenes::cap::{self, Method};
use dualfem::scenes::cap::{lambdas, GAUSS};
use dualfem::scenes::creep::{self as creep_scene, CreepRun, Outcome, PAPER_PRESSURES};
use dualfem::scenes::{balloon, disk, sheet};
use dualfem::shell::Edge;
use dualfem::solve::Scheme;
use std::time::Instant;

fn time<T>(f: impl Fn() -> T) -> (T, f64) {
    // best of 5 runs, in ms
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..5 {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
        out = Some(r);
    }
    (out.expect("ran"), best)
}

fn main() {
    println!(
        "{:<40} {:>10} {:>8} {:>14}",
        "scene / model", "ms", "iters", "error"
    );
    let p = disk::Params::hart_smith_crisp();
    let e =
        exact::inflated_disk::inflated_disk(p.c1, p.c2, p.radius, p.thickness, p.compare_stretch)
            .unwrap()
            .pressure;
    for d in disk::Discretization::study() {
        let (r, ms) = time(|| disk::run::<f64>(&p, d).unwrap());
        let err = (r.pressure_at_compare.unwrap() - e) / e;
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            format!("disk_inflation {}", r.model),
            ms,
            r.iterations,
            100.0 * err
        );
    }
    let sp = sheet::Params::paper(20.0);
    for n in [4, 8, 16] {
        let (r, ms) = time(|| sheet::run::<f64>(&sp, n).unwrap());
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            format!("sheet_stretch {} elements", r.elements),
            ms,
            r.iterations,
            100.0 * (r.edge_force_kg - 16.32) / 16.32
        );
    }
    let bp = balloon::Params::standard();
    let (c, ms) = time(|| balloon::run::<f64>(&bp).unwrap());
    let err = c
        .iter()
        .flat_map(|c| c.points.iter())
        .map(|q| ((q.pressure_fe - q.pressure_exact) / q.pressure_exact).abs())
        .fold(0.0, f64::max);
    println!(
        "{:<40} {:>10.2} {:>8} {:>13.4}%",
        "balloon (both materials, to λ = 4)",
        ms,
        c.iter().map(|c| c.iterations).sum::<usize>(),
        100.0 * err
    );
    let np = disk::Params::natural_rubber();
    let (r, ms) =
        time(|| disk::run::<f64>(&np, disk::Discretization::Spokes { rings: 4 }).unwrap());
    println!(
        "{:<40} {:>10.2} {:>8} {:>14}",
        format!("natural_rubber_disk {}", r.model),
        ms,
        r.iterations,
        "-"
    );
    // shells of revolution
    let hinged = cap::Params::shallow(Edge::Hinged);
    let exact = dualfem::exact::shallow_cap::cap_limit_load(
        hinged.lambda(),
        &dualfem::exact::shallow_cap::CapOptions {
            edge: dualfem::exact::shallow_cap::CapEdge::Hinged,
            nu: hinged.nu,
            modes: 40,
        },
    )
    .unwrap()
    .q_limit;
    for (n, m, name) in [
        (5, Method::ArcLength, "arc length"),
        (20, Method::ArcLength, "arc length"),
        (
            5,
            Method::LoadReversal { dq: 0.005 },
            "load reversal dq 0.005",
        ),
    ] {
        let (r, ms) = time(|| cap::run::<f64>(&hinged, n, GAUSS, m).unwrap());
        let err = (r.limits[0].2 - exact) / exact;
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            format!("shallow_cap hinged {} {name}", r.model),
            ms,
            r.iterations,
            100.0 * err
        );
    }
    let pm = cap::Params::pmma();
    for n in [6, 24] {
        let (r, ms) = time(|| cap::run::<f64>(&pm, n, GAUSS, Method::ArcLength).unwrap());
        let up = r.limits[0].2 * pm.p_classical();
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            format!("pmma_cap {} (upper vs paper 1885)", r.model),
            ms,
            r.iterations,
            100.0 * (up - 1885.0) / 1885.0
        );
    }
    let (worst, ms) = time(|| {
        let mut worst: f64 = 0.0;
        for lam in lambdas() {
            let mut p = cap::Params::with_lambda(lam);
            p.max_w_over_h = 1.6;
            let q = cap::run::<f64>(&p, 12, GAUSS, Method::ArcLength)
                .unwrap()
                .limits[0]
                .2;
            let e = dualfem::exact::shallow_cap::cap_limit_load(
                lam,
                &dualfem::exact::shallow_cap::CapOptions::new(
                    dualfem::exact::shallow_cap::CapEdge::Clamped,
                ),
            )
            .unwrap()
            .q_limit;
            worst = worst.max(((q - e) / e).abs());
        }
        worst
    });
    println!(
        "{:<40} {:>10.2} {:>8} {:>13.4}%",
        "cap_limit_loads scan (10 λ, 12el)",
        ms,
        "-",
        100.0 * worst
    );
    // creep buckling (Fig. 5): the paper's three histories, full Newton, default steps
    let (snaps, ms) = time(|| {
        PAPER_PRESSURES.map(|p| {
            let c = creep_scene::creep::<f64>(p, Scheme::Newton, &CreepRun::default()).unwrap();
            (c.outcome, c.steps + c.rejected)
        })
    });
    let fine: Vec<f64> = PAPER_PRESSURES
        .iter()
        .map(|&p| {
            let run = CreepRun {
                steps_per_decade: 160.0,
                max_increment: 0.25,
                ..CreepRun::default()
            };
            match creep_scene::creep::<f64>(p, Scheme::Newton, &run)
                .unwrap()
                .outcome
            {
                Outcome::Snap(t) | Outcome::Gradual(t) => t,
                Outcome::Neither => f64::NAN,
            }
        })
        .collect();
    let worst = snaps
        .iter()
        .zip(&fine)
        .map(|((o, _), f)| match o {
            Outcome::Snap(t) | Outcome::Gradual(t) => ((t - f) / f).abs(),
            Outcome::Neither => f64::NAN,
        })
        .fold(0.0, f64::max);
    println!(
        "{:<40} {:>10.2} {:>8} {:>13.4}%",
        "creep_buckling 3 histories (newton)",
        ms,
        snaps.iter().map(|s| s.1).sum::<usize>(),
        100.0 * worst
    );
    for scheme in [Scheme::Paper, Scheme::PaperFix] {
        let (n, ms) = time(|| {
            PAPER_PRESSURES.map(|p| {
                creep_scene::creep::<f64>(p, scheme, &CreepRun::default())
                    .unwrap()
                    .steps
            })
        });
        println!(
            "{:<40} {:>10.2} {:>8} {:>14}",
            format!("creep_buckling 3 histories ({})", scheme.name()),
            ms,
            n.iter().sum::<usize>(),
            "-"
        );
    }
    // §6.1 stiffened panel: three parts (triangles + two bar sets), against Kuhn at x = L − 2b
    let pp = dualfem::scenes::panel::Params::paper();
    let kuhn = pp
        .kuhn()
        .unwrap()
        .edge_stress(pp.length - 2.0 * pp.half_width);
    for (nx, ny) in [(24, 4), (96, 16)] {
        let (r, ms) = time(|| dualfem::scenes::panel::run::<f64>(&pp, nx, ny).unwrap());
        let s = dualfem::scenes::panel::stress_at(&r.exterior, pp.length - 2.0 * pp.half_width);
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            format!("stiffened_panel {} (vs Kuhn)", r.model),
            ms,
            r.iterations,
            100.0 * (s - kuhn) / kuhn
        );
    }
    let (_, ms) = time(|| {
        dualfem::app::figures::creep_life(&std::env::temp_dir().join("dualfem-timings")).unwrap()
    });
    println!(
        "{:<40} {:>10.2} {:>8} {:>14}",
        "creep_life (9 fractions + quasi-elastic)", ms, "-", "-"
    );
    // aluminium membrane (§6.2): plastic path to 3× first yield, error vs the 32×32 quarter mesh
    {
        use dualfem::scenes::aluminium::{first_yield, path, Load, Params};
        let ap = Params::paper();
        let py = first_yield::<f64>(&ap, 32, 50.0).unwrap().pressure;
        let w_ref = path(
            &ap,
            32,
            ap.plastic::<f64>().unwrap(),
            3.0 * py,
            Load::Follower,
        )
        .unwrap()
        .0
        .points
        .last()
        .unwrap()
        .1;
        for n in [4, 8, 16] {
            let ((w, it), ms) = time(|| {
                let (d, _) = path(
                    &ap,
                    n,
                    ap.plastic::<f64>().unwrap(),
                    3.0 * py,
                    Load::Follower,
                )
                .unwrap();
                (d.points.last().unwrap().1, d.iterations)
            });
            println!(
                "{:<40} {:>10.2} {:>8} {:>13.4}%",
                format!("aluminium plastic to 3 p_y, {} el", 8 * n * n),
                ms,
                it,
                100.0 * (w - w_ref) / w_ref
            );
        }
    }
    // Voigt creep (§4.2): the small-strain sheet against the Kelvin–Voigt closed form
    {
        use dualfem::scenes::voigt::{sheet_creep, SheetParams};
        let sp = SheetParams::standard();
        let stress = sp.young * 1e-4;
        let (c, ms) = time(|| sheet_creep::<f64>(&sp, stress).unwrap());
        let worst = c
            .points
            .iter()
            .map(|&(t, e)| (e - sp.closed_form(stress, t)).abs() / (stress / sp.young))
            .fold(0.0, f64::max);
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            "voigt_creep sheet (small strain)",
            ms,
            c.iterations,
            100.0 * worst
        );
    }
    // dynamics (issue 8): modal scenes, and the lowest 6 modes of a ~50 000-dof membrane
    {
        use dualfem::scenes::modes as sm;
        let ip = sm::InflatedParams {
            variants: false,
            ..sm::InflatedParams::standard()
        };
        for n in [100, 400] {
            let (r, ms) = time(|| sm::inflated_disk_axisym::<f64>(&ip, n).unwrap());
            println!(
                "{:<40} {:>10.2} {:>8} {:>14}",
                format!("inflated_disk_modes {} (5 p, 4 modes)", r.model),
                ms,
                "-",
                "-"
            );
        }
        let pp = sm::PrestressParams::standard();
        let (r, ms) = time(|| {
            sm::prestressed_disk::<f64>(&pp, sm::PrestressModel::Disk { rings: 24 }, 12).unwrap()
        });
        let worst = r
            .rows
            .iter()
            .map(|q| (q.omega / q.omega_exact - 1.0).abs())
            .fold(0.0, f64::max);
        println!(
            "{:<40} {:>10.2} {:>8} {:>13.4}%",
            format!("prestressed_disk_modes {} (12)", r.model),
            ms,
            "-",
            100.0 * worst
        );
        let bp = balloon::Params::standard();
        let (_, ms) = time(|| sm::balloon_modes::<f64>(&bp, 1e-6).unwrap());
        println!(
            "{:<40} {:>10.2} {:>8} {:>14}",
            "balloon_modes (2 materials, whole path)", ms, "-", "-"
        );
        for (p0, p1) in [(0.06, 0.0606), (0.06, 0.07)] {
            let (r, ms) = time(|| {
                sm::sudden_pressure_disk::<f64>(&sm::InflatedParams::standard(), 40, p0, p1, 40, 4)
                    .unwrap()
            });
            println!(
                "{:<40} {:>10.2} {:>8} {:>13.4}%",
                format!("sudden p {p0} -> {p1}: T_fe/T_1 - 1"),
                ms,
                160,
                100.0 * (r.period_fe / r.period_linear - 1.0)
            );
        }
        // 50 000-dof prestressed triangle disk: assembly of K and M, then 6 modes
        let rings = 74;
        let mooney = dualfem::material::Mooney::new(1.75, 0.15).unwrap();
        let (mesh, disk, u) = sm::prestretched_disk(10.0, rings, 0.2, mooney, 0.1).unwrap();
        let opts = dualfem::dynamics::EigenOptions::new(6);
        let (spec, ms) = time(|| disk.modes_about(1e-6, &u, 1.0, 1e-9, &opts).unwrap());
        println!(
            "{:<40} {:>10.2} {:>8} {:>14}",
            format!(
                "6 modes, {} dofs ({} triangles)",
                spec.n,
                mesh.triangles.len()
            ),
            ms,
            "-",
            format!("w1 {:.3}", spec.modes[0].omega())
        );
    }
}
