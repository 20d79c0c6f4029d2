//! Time and history: the Prony law (AD against the hand recursion and finite differences, the
//! recursion against the exact convolution), the shell element with history, the time
//! integrators (rollback, small-load creep against J(t), bad input) and the creep-buckling scenes.
use dualfem::exact::viscoelastic::PronySeries;
use dualfem::material::prony_hand::{prony_step_hand, unit_operator_hand};
use dualfem::material::{ConstitutiveLaw, MaterialError, Prony, PronyState};
use dualfem::scenes::creep::{self, CreepRun, Outcome, E_INF, TERMS};
use dualfem::solve::{
    integrate, Evolution, IntegrateError, LoadHistory, Scheme, TimeInputError, TimeOptions,
};
use dualfem::verify::{self, relative_difference, Check, States};
use nalgebra::{SVector, Vector3};
use num_dual::DualSVec;
use rand::Rng;

fn pmma() -> Prony<f64, 4> {
    Prony::new(E_INF, TERMS, 0.35).unwrap()
}

/// A random committed state (strains ~1e-2, hereditary integrals of the same order) and strain,
/// from the crate's one seeded generator; Δt from 0 to 10⁴ h.
fn sample(rng: &mut verify::Rng, k: usize) -> (PronyState<f64, 4>, SVector<f64, 3>, f64) {
    let mut v = |scale: f64| SVector::<f64, 3>::from_fn(|_, _| scale * rng.random_range(-1.0..1.0));
    let strain = v(1e-2);
    let hereditary = [v(5e-3), v(5e-3), v(5e-3), v(5e-3)];
    let e = v(2e-2);
    let dt = [0.0, 0.5, 20.0, 300.0, 1e4][k % 5];
    (PronyState { strain, hereditary }, e, dt)
}

#[test]
fn prony_ad_matches_hand_recursion_and_finite_differences() {
    let m = pmma();
    let mut rng = verify::rng(6);
    for k in 0..10 {
        let (state, e, dt) = sample(&mut rng, k);
        let h_prev: Vec<Vector3<f64>> = state.hereditary.to_vec();
        let hand = |x: &SVector<f64, 3>| {
            prony_step_hand(
                E_INF,
                &TERMS,
                0.35,
                5.0 / 6.0,
                &state.strain,
                &h_prev,
                x,
                dt,
            )
        };
        // the step's stress written once over duals (AD tangent) against the hand recursion and
        // its hand tangent, and both against central differences, around e
        let report = Check::residual(|x| m.stress(&x, &state, dt))
            .name(format!("Prony step, Δt = {dt} h, committed state {k}"))
            .hand(|x| hand(x).0, |x| hand(x).1)
            .candidate("response", |x| {
                let (_, sigma, c) = m.response(x, &state, dt);
                (sigma, c)
            })
            .states(States::perturb(e, SVector::repeat(1e-2)))
            .count(4)
            .seed(k as u64)
            .run();
        assert!(report.passed(), "{report}");
        // the production response (σ, ∂σ/∂e, candidate "response" above) is that AD route, and
        // advance is the recursion (to 1e-10: the hand formula's 1 − e^{−Δt/τ} cancels for
        // Δt ≪ τ, ε τ/Δt ≈ 4e-12 at Δt = 0.5 h, τ = 2·10⁴ h, where the production code uses expm1)
        let (_, _, h_hand) = hand(&e);
        let next = m.advance(&e, &state, dt);
        for j in 0..4 {
            assert!((next.hereditary[j] - h_hand[j]).amax() <= 1e-10 * h_hand[j].amax());
        }
        assert_eq!(next.strain, e);
    }
    // D̂ by AD equals the hand-typed operator
    assert!(relative_difference(m.unit_operator(), &unit_operator_hand(0.35, 5.0 / 6.0)) < 1e-14);
}

/// Drive the law along a strain history e(t) = ε(t) ê on a time grid; σ₁(t) at the grid points.
fn drive(m: &Prony<f64, 4>, times: &[f64], eps: impl Fn(f64) -> f64) -> Vec<f64> {
    let dir = SVector::from([1.0, 0.3, 0.1]);
    let mut state = m.initial_state();
    let mut out = Vec::new();
    let mut t_prev = 0.0;
    for &t in times {
        let e = dir * eps(t);
        let dt = t - t_prev;
        out.push(m.response(&e, &state, dt).1[0]);
        state = m.advance(&e, &state, dt);
        t_prev = t;
    }
    out
}

#[test]
fn recursion_reproduces_exact_relaxation_and_constant_rate() {
    let m = pmma();
    let exact = PronySeries::new(E_INF, TERMS.to_vec()).unwrap();
    let d0 = (m.unit_operator() * SVector::from([1.0, 0.3, 0.1]))[0];
    let times: Vec<f64> = (0..=60)
        .map(|k| 10f64.powf(-2.0 + k as f64 / 10.0))
        .collect();
    // step strain ε₀ at t = 0 (a Δt = 0 step), then held: σ = E(t) D̂ ε₀
    let mut grid = vec![0.0];
    grid.extend(&times);
    let eps0 = 1e-3;
    let s = drive(&m, &grid, |_| eps0);
    for (k, &t) in grid.iter().enumerate() {
        let want = exact.stress_step_strain(eps0, t) * d0;
        assert!(
            (s[k] - want).abs() <= 1e-8 * want.abs(),
            "relaxation at t = {t}"
        );
    }
    // constant strain rate from t = 0: exact for any Δt (strain linear in each step)
    let rate = 1e-5;
    let s = drive(&m, &times, |t| rate * t);
    for (k, &t) in times.iter().enumerate() {
        let want = exact.stress_constant_rate(rate, t) * d0;
        assert!(
            (s[k] - want).abs() <= 1e-8 * want.abs(),
            "constant rate at t = {t}"
        );
    }
}

#[test]
fn recursion_is_second_order_for_a_curved_strain_history() {
    // ε = ε₀ (t/T)²: exact σ = D̂ 2ε₀/T² [E_∞ t²/2 + Σ Eᵢ τᵢ (t − τᵢ (1 − e^{−t/τᵢ}))]
    let m = pmma();
    let d0 = (m.unit_operator() * SVector::from([1.0, 0.3, 0.1]))[0];
    let (eps0, tt) = (1e-3, 100.0);
    let exact = |t: f64| {
        let mut s = E_INF * t * t / 2.0;
        for &(e, tau) in &TERMS {
            s += e * tau * (t - tau * (1.0 - (-t / tau).exp()));
        }
        d0 * 2.0 * eps0 / (tt * tt) * s
    };
    let err = |n: usize| {
        let times: Vec<f64> = (1..=n).map(|k| tt * k as f64 / n as f64).collect();
        let s = drive(&m, &times, |t| eps0 * (t / tt).powi(2));
        (s[n - 1] - exact(tt)).abs() / exact(tt).abs()
    };
    let (e1, e2, e3) = (err(10), err(20), err(40));
    let order = ((e1 / e2).log2() + (e2 / e3).log2()) / 2.0;
    assert!(
        (order - 2.0).abs() < 0.1,
        "order {order} (errors {e1:e} {e2:e} {e3:e})"
    );
    assert!(e3 < 1e-4);
}

#[test]
fn shell_production_tangent_with_history_matches_reference_route_and_fd() {
    use dualfem::shell::{Shell4, ShellNode};
    let m = pmma();
    let nodes = [0.0, 1.0, 2.0, 3.0].map(|k: f64| {
        let phi = 0.3 + 0.1 * k;
        ShellNode {
            r: 30.0 * phi.sin(),
            z: 30.0 * phi.cos(),
            theta: std::f64::consts::FRAC_PI_2 - phi,
            h: 2.5,
        }
    });
    // nodes run toward larger φ: the normal (−z′, r′) points outward
    let el = Shell4::new(nodes, 4, 3).unwrap();
    let x_ref = el.x_ref();
    // Check::step: the committed Prony records of the 12 points and Δt are the parameters, the
    // displacements q the dofs. Reference residual, all AD: f(q) = Σ_p w_p (∂e_p/∂x)ᵀ σ(e_p; state_p,
    // Δt), ∂e_p/∂x by an inner forward-AD gradient of σ̄·e_p(v) at v = x.
    let mut k = 0;
    let report = Check::step(
        |g: &mut verify::Rng| {
            let q = SVector::<f64, 12>::from_fn(|i, _| {
                let s = g.random_range(-1.0..1.0);
                if i % 3 == 2 {
                    0.05 * s
                } else {
                    0.2 * s
                }
            });
            let history: Vec<PronyState<f64, 4>> =
                (0..el.n_points()).map(|p| sample(g, p).0).collect();
            let dt = [0.0, 5.0, 500.0][k % 3];
            k += 1;
            ((history, dt), q)
        },
        |(history, dt): &(Vec<PronyState<f64, 4>>, f64), q| {
            let x = x_ref.map(DualSVec::from_re) + q;
            let mut f = SVector::<DualSVec<f64, 12>, 12>::zeros();
            for (p, state) in history.iter().enumerate() {
                let s = m
                    .stress(&el.point_strain(p, &x), state, *dt)
                    .map(DualSVec::from_re);
                let (_, g) = num_dual::gradient(|v| el.point_strain(p, &v).dot(&s), &x);
                f += g.map(|v| v * el.point_weight(p));
            }
            f
        },
    )
    .name("shell with Prony history")
    .candidate("production", |(history, dt), q| {
        let (_, f, kt) = el.force_and_stiffness_step(&m, q, history, *dt);
        (f, kt)
    })
    .candidate("reference", |(history, dt), q| {
        let (_, f, kt) = el.force_and_stiffness_reference(&m, &(x_ref + q), history, *dt);
        (f, kt)
    })
    .count(6)
    .seed(7)
    .run();
    eprintln!("{report}");
    report.assert_passed();
}

#[test]
fn small_load_creep_follows_the_creep_compliance() {
    // at 1 % of the critical pressure the cap is nearly linear: w(t)/w(0⁺) = J(t)/J(0)
    let (problem, apex) = creep::window::<f64>(6, (4, 3)).unwrap();
    let load = LoadHistory::step_and_hold(19.0).unwrap();
    let mut opts = TimeOptions::new(Scheme::Newton, 1e5);
    opts.jump_increments = 1;
    let hist = integrate(&problem, &load, &opts).unwrap();
    let j = PronySeries::new(E_INF, TERMS.to_vec())
        .unwrap()
        .creep_compliance();
    let w0 = creep::apex_w(apex, &hist.points[1].u);
    assert!(w0 > 0.0);
    let mut checked = 0;
    for p in &hist.points[2..] {
        let ratio = creep::apex_w(apex, &p.u) / w0;
        let want = j.eval(p.t) / j.eval(0.0);
        assert!(
            (ratio / want - 1.0).abs() < 0.01,
            "t = {}: {ratio} vs {want}",
            p.t
        );
        checked += 1;
    }
    assert!(checked > 50 && hist.points.last().unwrap().t >= 1e5 * (1.0 - 1e-12));
}

#[test]
fn a_failed_history_keeps_every_converged_step_and_the_committed_state_unchanged() {
    let (problem, _) = creep::window::<f64>(6, (4, 3)).unwrap();
    // 1000 psi at t = 0, held; at t = 10 h the load jumps in one increment to 10⁸ psi (no
    // equilibrium near the cap anywhere)
    let fail =
        LoadHistory::new(vec![(0.0, 0.0), (0.0, 1000.0), (10.0, 1000.0), (10.0, 1e8)]).unwrap();
    let mut opts = TimeOptions::new(Scheme::Newton, 100.0);
    opts.jump_increments = 1;
    opts.newton.max_iterations = 8;
    let err = integrate(&problem, &fail, &opts).unwrap_err();
    let IntegrateError::Solve(err) = err else {
        panic!("expected a solve failure")
    };
    // the same history stopped at t = 10 h
    let ok = LoadHistory::new(vec![(0.0, 0.0), (0.0, 1000.0)]).unwrap();
    let mut opts10 = TimeOptions::new(Scheme::Newton, 10.0);
    opts10.jump_increments = 1;
    opts10.newton.max_iterations = 8;
    let reference = integrate(&problem, &ok, &opts10).unwrap();
    assert_eq!(err.converged.points.len(), reference.points.len());
    type State = <Prony<f64, 4> as ConstitutiveLaw<f64, 3>>::State;
    let states = |h| {
        problem
            .states::<State>(h, 0)
            .expect("the Prony states")
            .to_vec()
    };
    assert_eq!(
        states(&err.converged.history),
        states(&reference.history),
        "bit-for-bit"
    );
    assert_eq!(
        err.converged.points.last().unwrap().u,
        reference.points.last().unwrap().u
    );
    // and a step solved and discarded leaves the history as it was (it is only ever read)
    let before = states(&reference.history);
    let _ = problem.evaluate_step(
        &reference.points.last().unwrap().u,
        1e5,
        &reference.history,
        1.0,
    );
    let _ = Evolution::advance(
        &problem,
        &reference.points.last().unwrap().u,
        1e5,
        &reference.history,
        1.0,
    );
    assert_eq!(before, states(&reference.history));
}

#[test]
fn bad_viscoelastic_and_time_input_is_a_typed_error() {
    let bad_term = Prony::<f64, 2>::new(1.0, [(1.0, 1.0), (-1.0, 1.0)], 0.3);
    assert_eq!(
        bad_term,
        Err(MaterialError::NonPositiveTerm {
            name: "E_i",
            index: 2,
            value: -1.0
        })
    );
    assert!(matches!(
        Prony::<f64, 1>::new(1.0, [(1.0, 0.0)], 0.3),
        Err(MaterialError::NonPositiveTerm {
            name: "tau_i",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        Prony::<f64, 1>::new(0.0, [(1.0, 1.0)], 0.3),
        Err(MaterialError::NonPositive { name: "E_inf", .. })
    ));
    assert!(matches!(
        Prony::<f64, 1>::new(1.0, [(1.0, 1.0)], 0.5),
        Err(MaterialError::Elastic(_))
    ));
    assert!(Prony::<f64, 1>::new(1.0, [(f64::NAN, 1.0)], 0.3).is_err());
    assert!(matches!(
        LoadHistory::new(vec![(0.0, 0.0), (5.0, 1.0), (4.0, 1.0)]),
        Err(TimeInputError::NotMonotone { index: 2, .. })
    ));
    assert!(matches!(
        LoadHistory::new(vec![(0.0, 0.0), (f64::NAN, 1.0)]),
        Err(TimeInputError::NotFinite { index: 1, .. })
    ));
    let (problem, _) = creep::window::<f64>(6, (4, 3)).unwrap();
    let load = LoadHistory::step_and_hold(100.0).unwrap();
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut opts = TimeOptions::new(Scheme::Newton, 10.0);
        opts.first_step = dt;
        match integrate(&problem, &load, &opts) {
            Err(IntegrateError::Input(TimeInputError::NonPositive { name, .. })) => {
                assert!(name.contains("Δt"))
            }
            other => panic!("Δt = {dt}: {:?}", other.map(|h| h.points.len())),
        }
    }
}

#[test]
fn fig5_eighty_percent_snaps_near_the_papers_time_and_sixty_percent_creeps_through() {
    let pcr = creep::instantaneous_upper_critical::<f64>(6, (4, 3)).unwrap();
    // our instantaneous maximum with E(0) = 4.5082e5 psi: the elastic 1923.5 psi scaled by E(0)/4.5e5
    assert!(
        (pcr / (1923.5 * 4.5082 / 4.5) - 1.0).abs() < 5e-4,
        "p_cr {pcr}"
    );
    let run = CreepRun::default();
    let c80 = creep::creep::<f64>(0.8 * pcr, Scheme::Newton, &run).unwrap();
    let Outcome::Snap(t80) = c80.outcome else {
        panic!("80 % did not snap: {:?}", c80.outcome)
    };
    // the paper: snap-through at 80 %, its oscillations starting at t = 60 h; within 5 %
    assert!((t80 / 60.0 - 1.0).abs() < 0.05, "snap at {t80} h");
    // the snap is converged in Δt: a four times finer grid moves it by less than 1 %
    let fine = CreepRun {
        steps_per_decade: 80.0,
        ..run
    };
    let Outcome::Snap(t80f) = creep::creep::<f64>(0.8 * pcr, Scheme::Newton, &fine)
        .unwrap()
        .outcome
    else {
        panic!("fine grid did not snap")
    };
    assert!((t80 / t80f - 1.0).abs() < 0.01, "{t80} vs {t80f}");
    let c60 = creep::creep::<f64>(0.6 * pcr, Scheme::Newton, &run).unwrap();
    assert!(
        matches!(c60.outcome, Outcome::Gradual(_)),
        "{:?}",
        c60.outcome
    );
    // the far branch: the snapped apex deflection lies beyond the instantaneous load minimum
    // (w = 7.1 in on the elastic path)
    let snapped = c80
        .points
        .iter()
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(snapped > 7.1);
}

#[test]
fn quasi_elastic_life_is_conservative_and_life_falls_with_load() {
    let pcr = creep::instantaneous_upper_critical::<f64>(6, (4, 3)).unwrap();
    let prony = PronySeries::new(E_INF, TERMS.to_vec()).unwrap();
    let mut last = f64::INFINITY;
    for f in [0.7, 0.8, 0.9] {
        let c = creep::creep::<f64>(f * pcr, Scheme::Newton, &CreepRun::default()).unwrap();
        let Outcome::Snap(t) = c.outcome else {
            panic!("{f}: {:?}", c.outcome)
        };
        let tq = prony.quasi_elastic_life(f).unwrap().unwrap();
        assert!(
            tq < t && t < last,
            "{f}: newton {t} h, quasi-elastic {tq} h"
        );
        last = t;
    }
}
