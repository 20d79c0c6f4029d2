//! The Voigt–Mooney loop of the §6.5 natural-rubber disk (Fig. 13's counterpart, issue 18).
use dualfem::exact::inflated_disk::inflated_disk;
use dualfem::scenes::rubber_loop::{fit, pole_recovery, run, Params, Phase, KG_CM2_PER_MM_WATER};

#[test]
fn the_fitted_loop_reaches_5_leaves_1_25_recovers_and_dissipates() {
    let p = Params::natural_rubber();
    let l = fit::<f64>(&p).unwrap();
    // the two targets to the fit's tolerance (1e-4 in stretch)
    assert!((l.held - 5.0).abs() <= p.fit_tolerance, "held {}", l.held);
    assert!(
        (l.residual - 1.25).abs() <= p.fit_tolerance,
        "residual {}",
        l.residual
    );
    // 24 h at zero pressure is some 2400 decay times τ/(2(1 − ν)): flat to round-off
    assert!(
        (l.recovered - 1.0).abs() <= 1e-12,
        "recovered {}",
        l.recovered
    );
    // a cheap fit: a handful of trials
    assert!(l.trials.len() <= 8, "{} trials", l.trials.len());
    // during the hold the stretch creeps monotonically toward the elastic state at the top
    // pressure and stays below it (the exact membrane's pressure at the held stretch is below
    // the top pressure)
    let hold: Vec<f64> = l
        .run
        .points
        .iter()
        .filter(|q| q.phase == Phase::Hold)
        .map(|q| q.pole_stretch)
        .collect();
    assert!(hold.windows(2).all(|w| w[1] > w[0]));
    let d = &p.disk;
    let p_held = inflated_disk(d.c1, d.c2, d.radius, d.thickness, l.held)
        .unwrap()
        .pressure;
    assert!(p_held < l.top_pressure, "{p_held} vs {}", l.top_pressure);
    // dissipation: at every pressure level the unloading stretch (end of its stage) is above
    // the loading stretch (end of its stage)
    let s = p.schedule;
    for k in 1..s.stages {
        let up = l.run.stretch_at(k as f64 * s.stage).unwrap();
        let down = l
            .run
            .stretch_at(s.held() + (s.stages - k) as f64 * s.stage)
            .unwrap();
        assert!(down > up, "level {k}: loading {up}, unloading {down}");
    }
    let mm = l.top_pressure / KG_CM2_PER_MM_WATER;
    assert!((80.0..86.0).contains(&mm), "top pressure {mm} mm of water");
}

#[test]
fn a_long_hold_tends_to_the_elastic_state() {
    // Voigt: at a held pressure the creep ends at the elastic equilibrium. A 200 h hold at the
    // fitted constants' neighbourhood (τ = 35 s, 82.8 mm of water): the exact membrane's
    // pressure at the held stretch is the top pressure within 0.5 % (the 20-frustum mesh's
    // error in pressure at λ ≈ 6 is a few 1e-3; the creep's remaining lag is far smaller)
    let mut p = Params::natural_rubber();
    p.schedule.hold = 200.0 * 3600.0;
    let top = 82.8 * KG_CM2_PER_MM_WATER;
    let r = run::<f64>(&p, 35.0, top, p.schedule.held()).unwrap();
    let held = r.stretch_at(p.schedule.held()).unwrap();
    let d = &p.disk;
    let pe = inflated_disk(d.c1, d.c2, d.radius, d.thickness, held)
        .unwrap()
        .pressure;
    assert!(
        (pe - top).abs() <= 5e-3 * top,
        "λ {held}: exact p {pe} vs {top}"
    );
}

#[test]
fn the_finite_element_recovery_follows_the_stress_free_pole() {
    // where the FE recovery at zero pressure converges (τ = 52.5 s, 73.8 mm: residual ≈ 1.25),
    // its pole stretch over the first 10 min follows the stress-free pole's law within 5e-3:
    // the FE steps by backward Euler (Δt up to 10 s against a decay time of 37 s), whose lag
    // was 1.8e-3 against the same law by backward Euler on the FE's time grid, 4e-3 against the
    // law integrated exactly
    let mut p = Params::natural_rubber();
    p.first_step = 5.0;
    p.steps_per_decade = 20.0;
    let (tau, top) = (52.539, 73.7925 * KG_CM2_PER_MM_WATER);
    let off = p.schedule.unloaded();
    let r = run::<f64>(&p, tau, top, off + 600.0).unwrap();
    let l0 = r.stretch_at(off).unwrap();
    assert!((l0 - 1.25).abs() < 0.01, "residual {l0}");
    let rec: Vec<(f64, f64)> = r
        .points
        .iter()
        .filter(|q| q.t > off)
        .map(|q| (q.t - off, q.pole_stretch))
        .collect();
    let times: Vec<f64> = rec.iter().map(|q| q.0).collect();
    let law = pole_recovery(&p, tau, l0, &times);
    for (&(t, fe), l) in rec.iter().zip(&law) {
        assert!((fe - l).abs() <= 5e-3, "t = {t} s: FE {fe}, law {l}");
    }
}

#[test]
fn a_recovery_newton_cannot_follow_is_a_typed_error_not_an_endless_search() {
    // at the fitted constants the FE membrane at zero pressure has almost no stiffness and
    // Newton fails in the first recovery step: the integrator reports it, with the loop's
    // converged steps, instead of searching for a far branch of a snap at no load (which it
    // did without end before)
    let p = Params::natural_rubber();
    let off = p.schedule.unloaded();
    match run::<f64>(&p, 35.13, 82.84 * KG_CM2_PER_MM_WATER, off + 600.0) {
        Err(e) => {
            let e = e.to_string();
            assert!(
                e.contains("converged steps") && e.contains("load factor 0"),
                "{e}"
            );
        }
        // (a Newton that follows the recovery would be as good an answer)
        Ok(r) => {
            let last = r.points.last().map_or(0.0, |q| q.t);
            assert!(
                (last - (off + 600.0)).abs() < 1e-6,
                "stopped at t = {last} s"
            );
        }
    }
}
