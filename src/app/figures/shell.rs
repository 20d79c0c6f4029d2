//! The Larsen–Popov figures: shallow cap (Fig. 3), clamped-cap limit loads against λ, and the
//! instantaneous PMMA window (Fig. 4).
use super::{chart, series as s, Comparison, FigureError};
use crate::exact::shallow_cap::{cap_limit_load, cap_path, CapEdge, CapOptions};
use crate::report::{write_csv, write_figure, Cell, Style, Table};
use crate::scenes::cap::{self, lambdas, Method, Params, GAUSS};
use crate::shell::Edge;
use std::path::Path;

fn cap_edge(e: Edge) -> CapEdge {
    match e {
        Edge::Clamped => CapEdge::Clamped,
        Edge::Hinged => CapEdge::Hinged,
    }
}

/// Where the PMMA window's critical pressures of the paper come from.
const PMMA_PAPER: &str = "Larsen & Popov 1974";

/// Fig. 4 drawn from the rows of `pmma_cap.csv` (`path`) and `pmma_cap_limits.csv` (`limits`):
/// the arc-length paths, the load-reversal states (a line up to the first reversal; after it
/// the states as markers, since one correction per increment lets them drift off equilibrium
/// and consecutive states jump between branches), our limit points where they are, and the
/// paper's critical pressures.
fn pmma_chart(path: &Table, limits: &Table) -> crate::report::Chart {
    let is = |t: &Table, r: &[Cell], col: &str, v: &str| t.text(r, col) == Some(v);
    // every state in the frame: the post-snap branch of the load reversal runs to 12.7 in
    let w_max = path
        .points("apex_w_in", "pressure_psi", |_| true)
        .iter()
        .fold(10.0f64, |m, p| m.max(p.0 * 1.05));
    let mut series = Vec::new();
    for (model, method, style) in [
        ("6el", "arc length", Style::Markers),
        ("24el", "arc length", Style::Line),
    ] {
        series.push(
            s(
                format!("{model} {method}"),
                path.points("apex_w_in", "pressure_psi", |r| {
                    is(path, r, "model", model) && is(path, r, "method", method)
                }),
                style,
            )
            .of_groups([model, method]),
        );
    }
    let reversal = path.points("apex_w_in", "pressure_psi", |r| {
        is(path, r, "method", "load reversal")
    });
    let first = reversal
        .windows(2)
        .position(|w| w[1].1 < w[0].1)
        .map_or(reversal.len(), |k| k + 1);
    series.push(
        s(
            "6el load reversal, to its first reversal",
            reversal[..first].to_vec(),
            Style::Line,
        )
        .of_groups(["6el", "load reversal"]),
    );
    series.push(
        s(
            "6el load reversal after it (states drift off equilibrium)",
            reversal[first..].to_vec(),
            Style::Markers,
        )
        .of_groups(["6el", "load reversal"]),
    );
    for model in ["6el", "24el"] {
        let pts = limits.points("apex_w_in", "pressure_psi", |r| {
            is(limits, r, "model", model) && is(limits, r, "method", "arc length")
        });
        let label = pts
            .iter()
            .map(|(w, p)| format!("{p:.1} at {w:.2}"))
            .collect::<Vec<_>>()
            .join(", ");
        series.push(
            s(
                format!("{model} limit points (psi at in): {label}"),
                pts,
                Style::Markers,
            )
            .of_groups([model, "arc length"]),
        );
    }
    for row in limits
        .rows
        .iter()
        .filter(|r| is(limits, r, "model", PMMA_PAPER))
    {
        let (Some(kind), Some(p)) = (limits.text(row, "kind"), limits.num(row, "pressure_psi"))
        else {
            continue;
        };
        series.push(
            s(
                format!("{PMMA_PAPER}: {kind} {p:.0} psi"),
                vec![(0.0, p), (w_max, p)],
                Style::Dashed,
            )
            .of_groups([PMMA_PAPER, kind]),
        );
    }
    let mut c = chart(
        "PMMA window (R 31.57 in, h 2.5 in, α 36°, clamped), instantaneous",
        "apex displacement w (in)",
        "pressure (psi)",
        series,
    );
    // room above the paths for the legend
    c.x_range = Some((0.0, w_max));
    c.y_range = Some((0.0, 3100.0));
    c
}

/// `shallow_cap.csv`'s rows of the exact shallow-shell solution (`exact::shallow_cap`).
const SHALLOW_EXACT: &str = "exact shallow-shell";

/// Fig. 3: the shallow cap, clamped and hinged, 5 elements and a converged mesh, arc length and
/// the paper's load reversal, against the exact shallow-shell solution.
pub fn shallow_cap(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let mut t = Table::new(&[
        "model",
        "edge",
        "method",
        "apex_w_over_h",
        "q",
        "pressure_psi",
        "negative_eigenvalues",
    ]);
    let mut series = Vec::new();
    let mut out = Vec::new();
    for edge in [Edge::Clamped, Edge::Hinged] {
        let p = Params::shallow(edge);
        let pcl = p.p_classical();
        let exact = cap_path(
            p.lambda(),
            p.max_w_over_h,
            &CapOptions {
                edge: cap_edge(edge),
                nu: p.nu,
                modes: 40,
            },
        )
        .ok();
        for (n, method, name) in [
            (5, Method::ArcLength, "arc length"),
            (20, Method::ArcLength, "arc length"),
            (5, Method::LoadReversal { dq: 0.005 }, "load reversal"),
        ] {
            let r = cap::run::<f64>(&p, n, GAUSS, method)?;
            for (&(w, q), neg) in r.points.iter().zip(&r.negative_eigenvalues) {
                // −1 where the inertia is unknown (non-symmetric tangent)
                let neg = neg.map_or(-1, |n| n as i64);
                t.push(vec![
                    Cell::from(r.model.as_str()),
                    edge.name().into(),
                    name.into(),
                    w.into(),
                    q.into(),
                    (q * pcl).into(),
                    Cell::from(neg),
                ])?;
            }
            let style = if n == 5 && name == "arc length" {
                Style::Markers
            } else {
                Style::Line
            };
            series.push(
                s(
                    format!("{} {} {}", edge.name(), r.model, name),
                    t.points("apex_w_over_h", "q", |row| {
                        let has = |col: &str, v: &str| t.text(row, col) == Some(v);
                        has("model", &r.model) && has("edge", edge.name()) && has("method", name)
                    }),
                    style,
                )
                .of_groups([r.model.as_str(), edge.name(), name]),
            );
            if n == 20 {
                match r.limits.first() {
                    Some(&(_, w, q)) => {
                        let refq = crate::exact::shallow_cap::cap_limit_load(
                            p.lambda(),
                            &CapOptions {
                                edge: cap_edge(edge),
                                nu: p.nu,
                                modes: 40,
                            },
                        )
                        .ok()
                        .map(|l| l.q_limit);
                        out.push(Comparison::new(
                            "shallow_cap",
                            format!(
                                "{} 20el upper q (ref: shallow-shell exact), w/h = {w:.3}",
                                edge.name()
                            ),
                            refq,
                            q,
                        ));
                    }
                    None => out.push(Comparison::new(
                        "shallow_cap",
                        format!(
                            "{} 20el: no limit point up to w/h = 3 (λ = {:.3})",
                            edge.name(),
                            p.lambda()
                        ),
                        None,
                        f64::NAN,
                    )),
                }
            }
        }
        if let Some(e) = exact {
            // the closed form's rows: no pressure tangent, so no inertia
            for &(w, q) in &e {
                t.push(vec![
                    Cell::from(SHALLOW_EXACT),
                    edge.name().into(),
                    "Chebyshev collocation".into(),
                    w.into(),
                    q.into(),
                    (q * pcl).into(),
                    Cell::from(""),
                ])?;
            }
            series.push(
                s(
                    format!("{} exact shallow-shell", edge.name()),
                    t.points("apex_w_over_h", "q", |row| {
                        t.text(row, "model") == Some(SHALLOW_EXACT)
                            && t.text(row, "edge") == Some(edge.name())
                    }),
                    Style::Dashed,
                )
                .of_groups([SHALLOW_EXACT, edge.name()]),
            );
        }
    }
    write_csv(&dir.join("shallow_cap.csv"), &t)?;
    let c = chart(
        "Shallow spherical cap R = 50 in, h = 0.1 in, α = 4.48° (λ = 3.16)",
        "apex deflection w/h",
        "q = p / p_cl",
        series,
    );
    write_figure(
        &dir.join("shallow_cap.png"),
        std::slice::from_ref(&c),
        1,
        &[&t],
    )?;
    Ok(out)
}

/// The clamped cap's axisymmetric limit loads q(λ) read from the literature: (name, where the
/// values come from, (λ, q_limit) points).
type Literature = (&'static str, &'static str, &'static [(f64, f64)]);
const LITERATURE_LIMIT_LOADS: [Literature; 2] = [
    (
        "Teng & Rotter 1989",
        "Teng & Rotter 1989, axisymmetric limit loads of clamped shallow caps (table)",
        &[
            (4.0, 0.563),
            (5.0, 0.615),
            (5.5, 0.746),
            (6.0, 0.972),
            (7.0, 1.046),
            (8.0, 1.109),
        ],
    ),
    (
        "Budiansky 1959 (via Teng & Rotter)",
        "Budiansky 1959, as tabulated by Teng & Rotter 1989",
        &[
            (4.0, 0.578),
            (5.0, 0.629),
            (5.5, 0.789),
            (6.0, 0.995),
            (7.0, 1.068),
            (8.0, 1.13),
        ],
    ),
];

/// The clamped shallow cap's axisymmetric limit load against λ (ν = 0.3), drawn from
/// `cap_limit_loads.csv` and the literature's rows in `cap_limit_loads_literature.csv`.
pub fn cap_limit_loads(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let mut t = Table::new(&["lambda", "q_limit", "q_limit_exact", "apex_w_over_h"]);
    let mut out = Vec::new();
    for lam in lambdas() {
        let p = Params::with_lambda(lam);
        let r = cap::run::<f64>(&p, 12, GAUSS, Method::ArcLength)?;
        let Some(&(_, w, q)) = r.limits.first() else {
            continue;
        };
        let e = cap_limit_load(lam, &CapOptions::new(CapEdge::Clamped))
            .ok()
            .map(|l| l.q_limit);
        t.push(vec![
            Cell::from(lam),
            q.into(),
            e.unwrap_or(f64::NAN).into(),
            w.into(),
        ])?;
        out.push(Comparison::new(
            "cap_limit_loads",
            format!("q_limit at λ = {lam} (ref: shallow-shell exact)"),
            e,
            q,
        ));
    }
    write_csv(&dir.join("cap_limit_loads.csv"), &t)?;
    let mut refs = Table::new(&["model", "lambda", "q_limit", "source"]);
    for (model, source, points) in LITERATURE_LIMIT_LOADS {
        for &(lam, q) in points {
            refs.push(vec![
                Cell::from(model),
                lam.into(),
                q.into(),
                Cell::from(source),
            ])?;
        }
    }
    write_csv(&dir.join("cap_limit_loads_literature.csv"), &refs)?;
    let mut series = vec![
        s(
            "dualfem, 12 cubic elements (R/h = 400)",
            t.points("lambda", "q_limit", |_| true),
            Style::LineMarkers,
        )
        .of_group("q_limit"),
        s(
            "shallow-shell exact (Chebyshev collocation)",
            t.points("lambda", "q_limit_exact", |_| true),
            Style::Dashed,
        )
        .of_group("q_limit_exact"),
    ];
    for (model, _, _) in LITERATURE_LIMIT_LOADS {
        series.push(s(
            model,
            refs.points("lambda", "q_limit", |r| {
                refs.text(r, "model") == Some(model)
            }),
            Style::Markers,
        ));
    }
    let c = chart(
        "Clamped shallow spherical cap: axisymmetric limit load (ν = 0.3)",
        "λ = [12(1-ν²)]^(1/4) α (R/h)^(1/2)",
        "q_limit = p / p_cl",
        series,
    );
    write_figure(
        &dir.join("cap_limit_loads.png"),
        std::slice::from_ref(&c),
        1,
        &[&t, &refs],
    )?;
    Ok(out)
}

/// Fig. 4: the PMMA window under instantaneous pressure, 6 elements and a converged mesh, and the
/// paper's load-reversal scheme.
pub fn pmma_cap(dir: &Path) -> Result<Vec<Comparison>, FigureError> {
    let p = Params::pmma();
    let pcl = p.p_classical();
    let h = p.thickness;
    let mut t = Table::new(&["model", "method", "apex_w_in", "pressure_psi"]);
    let mut lim = Table::new(&["model", "method", "kind", "pressure_psi", "apex_w_in"]);
    let mut out = Vec::new();
    for (n, method, name) in [
        (6, Method::ArcLength, "arc length"),
        (24, Method::ArcLength, "arc length"),
        (6, Method::LoadReversal { dq: 0.01 }, "load reversal"),
    ] {
        let r = cap::run::<f64>(&p, n, GAUSS, method)?;
        let pts: Vec<(f64, f64)> = r.points.iter().map(|&(w, q)| (w * h, q * pcl)).collect();
        for &(w, pr) in &pts {
            t.push(vec![
                Cell::from(r.model.as_str()),
                name.into(),
                w.into(),
                pr.into(),
            ])?;
        }
        // the first maximum and the minimum after it
        let upper = r
            .limits
            .iter()
            .find(|l| l.0 == crate::solve::CriticalKind::LimitMaximum);
        let lower = r
            .limits
            .iter()
            .find(|l| l.0 == crate::solve::CriticalKind::LimitMinimum);
        for (kind, l, paper) in [("upper", upper, 1885.0), ("lower", lower, 1780.0)] {
            if let Some(&(_, w, q)) = l {
                lim.push(vec![
                    Cell::from(r.model.as_str()),
                    name.into(),
                    kind.into(),
                    (q * pcl).into(),
                    (w * h).into(),
                ])?;
                out.push(Comparison::new(
                    "pmma_cap",
                    format!("{} {} {} critical pressure, psi", r.model, name, kind),
                    Some(paper),
                    q * pcl,
                ));
            }
        }
    }
    // the paper's critical pressures (its text gives no deflections for them)
    for (kind, paper) in [("upper", 1885.0), ("lower", 1780.0)] {
        lim.push(vec![
            Cell::from(PMMA_PAPER),
            "text (pressures only)".into(),
            kind.into(),
            Cell::from(paper),
            Cell::from(""),
        ])?;
    }
    write_csv(&dir.join("pmma_cap.csv"), &t)?;
    write_csv(&dir.join("pmma_cap_limits.csv"), &lim)?;
    let c = pmma_chart(&t, &lim);
    write_figure(
        &dir.join("pmma_cap.png"),
        std::slice::from_ref(&c),
        1,
        &[&t, &lim],
    )?;
    Ok(out)
}
