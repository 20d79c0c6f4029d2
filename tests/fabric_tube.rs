//! The fabric tube (issue 18, item 4): the FE segment against the closed form of the uniform
//! state, per angle; the two-ply tube's twist; where its axial strain changes sign.
//!
//! Tolerances. The FE segment is in exactly the uniform state of the endless faceted tube (its
//! end rings agree to round-off, and a three-row segment repeats the one-row state), so what separates it from the closed form is the faceting only:
//! a polygon of N sides carries the hoop tension p·r·cos(π/N) (its apothem, not its radius)
//! and a flat triangle sees the twist's shear reduced by about cos(π/N) — errors of
//! ½(π/N)² of the strains. The stretches are held to 2(π/N)² times the largest strain at
//! that angle (measured: at most 0.6, and 1.5 for the two-ply axial stretch at 60°, where the
//! axial strain is small against the hoop one), and the test at N = 32 and 64 checks that they
//! are second order. The one-way diagonals of the mesh are chiral: they add a parasitic twist
//! of first order in π/N (−2.2e-5 rad/cm at 0°, −3.0e-5 at 90° with N = 64, where the
//! continuum has none; halved from N = 32), so the twist is held to (π/N)/5 times the largest
//! strain over R, and the convergence test checks the first order.
use dualfem::exact::fabric_tube::{
    axial_strain_crossing, linear_crossing, membrane_stiffness, Layup,
};
use dualfem::scenes::fabric_tube::{fe_crossing, fe_crossings, mesh, netting_angle_deg, run};
use dualfem::scenes::fabric_tube::{sweep_ply, Params, Ply, Row};
use std::f64::consts::PI;

/// |FE − closed form| of hoop, axial and fibre stretch, and of the twist times R.
fn errors(r: &Row, radius: f64) -> [f64; 4] {
    let (f, c) = (&r.fe, &r.closed_form);
    [
        (f.hoop_stretch - c.hoop_stretch).abs(),
        (f.axial_stretch - c.axial_stretch).abs(),
        (f.fibre_stretch - c.fibre_stretch).abs(),
        (f.twist_per_length - c.twist_per_length).abs() * radius,
    ]
}

/// The strain scale the faceting error is a fraction of: the largest small-strain component
/// (ε_z, ε_θ, 2ε_zθ) that the hoop force pR alone or the axial force pR/2 alone produces at
/// that angle (near the two-ply crossing the two cancel in the axial strain; their errors do
/// not, since the faceting changes the hoop force and not the axial one).
fn strain_scale(p: &Params, r: &Row) -> f64 {
    let layup = match r.ply {
        Ply::Single => Layup::Single(r.angle_deg.to_radians()),
        Ply::Balanced => Layup::Balanced(r.angle_deg.to_radians()),
    };
    let a = membrane_stiffness(&p.tube, layup);
    let idx = [(0, 0), (1, 1), (0, 1)];
    let m = nalgebra::Matrix3::from_fn(|i, j| a[idx[i].0][idx[i].1][idx[j].0][idx[j].1]);
    let inv = m.try_inverse().unwrap();
    let pr = p.pressure * p.tube.radius;
    let axial = inv * nalgebra::Vector3::new(0.5 * pr, 0.0, 0.0);
    let hoop = inv * nalgebra::Vector3::new(0.0, pr, 0.0);
    axial.amax().max(hoop.amax())
}

#[test]
fn fe_segment_matches_the_closed_form_at_every_angle() {
    let p = Params::standard();
    let t = std::time::Instant::now();
    let sweep = run(&p).unwrap();
    eprintln!("sweep of both tubes: {:?}", t.elapsed());
    let k = (PI / p.around as f64).powi(2);
    let radius = p.tube.radius;
    assert_eq!(sweep.single.len(), 20);
    for r in sweep.single.iter().chain(&sweep.balanced) {
        let scale = strain_scale(&p, r);
        let [hoop, axial, fibre, twist] = errors(r, radius);
        eprintln!(
            "{:?} {:5.2}°: hoop {:.2e} axial {:.2e} fibre {:.2e} twist·R {:.2e} (scale {scale:.3})",
            r.ply, r.angle_deg, hoop, axial, fibre, twist
        );
        // the segment is uniform end to end
        assert!(r.nonuniformity < 1e-12, "{r:?}");
        for (what, e) in [("hoop", hoop), ("axial", axial), ("fibre", fibre)] {
            assert!(
                e <= 2.0 * k * scale,
                "{what} at {}°: {e:e} > {:e}",
                r.angle_deg,
                2.0 * k * scale
            );
        }
        let twist_tol = PI / p.around as f64 / 5.0 * scale;
        assert!(
            twist <= twist_tol,
            "twist at {}°: {twist:e} > {twist_tol:e}",
            r.angle_deg
        );
    }
    // the single ply twists (rad/cm, of order 1e-2 between 40° and 70°), the two-ply does not:
    // its closed form is zero by symmetry, the FE's is the mesh's parasitic twist
    let single_max = sweep
        .single
        .iter()
        .map(|r| r.fe.twist_per_length.abs())
        .fold(0.0, f64::max);
    assert!(single_max > 9e-3, "{single_max}");
    for r in &sweep.balanced {
        assert_eq!(r.closed_form.twist_per_length, 0.0);
        assert!(
            r.fe.twist_per_length.abs() < 5e-3 * single_max,
            "two-ply twist {} at {}°",
            r.fe.twist_per_length,
            r.angle_deg
        );
    }
}

#[test]
fn faceting_error_is_second_order_and_the_parasitic_twist_first() {
    let angles = vec![0.0, 30.0, 60.0, 90.0];
    let solve = |n: usize, ply: Ply| {
        let p = Params {
            around: n,
            angles_deg: angles.clone(),
            ..Params::standard()
        };
        sweep_ply(&p, &mesh(&p).unwrap(), ply).unwrap()
    };
    let radius = Params::standard().tube.radius;
    for ply in [Ply::Single, Ply::Balanced] {
        let (coarse, fine) = (solve(32, ply), solve(64, ply));
        for (c, f) in coarse.iter().zip(&fine) {
            let (ec, ef) = (errors(c, radius), errors(f, radius));
            // hoop and axial stretch: error ratio 4 (second order) where the error is above
            // round-off. Not asserted for the single ply between 0° and 90°: there its
            // first-order parasitic twist couples into the stretches through the shear
            // couplings, and the two parts of the error (of either sign) mix: measured ratios
            // 2.9 to 6.9
            let coupled = ply == Ply::Single && c.angle_deg > 0.0 && c.angle_deg < 90.0;
            for i in 0..2 {
                if ef[i] > 1e-9 {
                    let ratio = ec[i] / ef[i];
                    eprintln!("{ply:?} {}° [{i}]: error ratio {ratio:.3}", c.angle_deg);
                    if !coupled {
                        assert!(
                            (3.5..4.5).contains(&ratio),
                            "{ply:?} {}° [{i}]: {ratio}",
                            c.angle_deg
                        );
                    }
                }
            }
        }
        // the parasitic twist where the continuum has none (0°, 90°): halved
        for i in [0, 3] {
            let ratio = coarse[i].fe.twist_per_length / fine[i].fe.twist_per_length;
            assert!(
                (1.9..2.1).contains(&ratio),
                "{ply:?} {}°: {ratio}",
                angles[i]
            );
        }
    }
}

#[test]
fn two_ply_axial_strain_changes_sign_near_the_netting_angle() {
    let p = Params::standard();
    let balanced = sweep_ply(&p, &mesh(&p).unwrap(), Ply::Balanced).unwrap();
    let (lo, hi, fe) = fe_crossing(&balanced).unwrap();
    let (lo_r, hi_r) = (lo.to_radians(), hi.to_radians());
    let closed = axial_strain_crossing(&p.tube, p.pressure, lo_r, hi_r)
        .unwrap()
        .to_degrees();
    let linear = linear_crossing(&p.tube, lo_r, hi_r).unwrap().to_degrees();
    let netting = netting_angle_deg();
    eprintln!(
        "two-ply crossing: FE {fe:.3}° in [{lo}, {hi}], closed form {closed:.3}°, linear {linear:.3}°, netting {netting:.3}°"
    );
    // between the bracketing samples, and the FE's interpolated angle close to the closed form
    assert!(lo < fe && fe < hi && lo < closed && closed < hi);
    assert!((fe - closed).abs() < 0.05, "{fe} vs {closed}");
    // the core's stiffness moves the small-strain crossing below arctan √2, the finite strain
    // moves it further
    assert!(linear < netting && closed < linear);
    // and the other sign change, just above 0°: the axial fibres barely stretch while the
    // core contracts
    let all = fe_crossings(&balanced);
    assert_eq!(all.len(), 2, "{all:?}");
    assert!(all[0].1 <= 5.0);
}

/// The one-row segment of the scene has no end effect to show in its own rows: three rows
/// (measured on the middle one) give the same state, uniform end to end, to Newton's
/// tolerance (1e-11 of the forces; measured differences up to 5e-12).
#[test]
fn a_longer_segment_repeats_the_one_row_state() {
    let angles = vec![0.0, 35.0, 60.0, 90.0];
    let solve = |rows: usize, ply: Ply| {
        let p = Params {
            rows,
            angles_deg: angles.clone(),
            ..Params::standard()
        };
        sweep_ply(&p, &mesh(&p).unwrap(), ply).unwrap()
    };
    assert_eq!(Params::standard().rows, 1);
    for ply in [Ply::Single, Ply::Balanced] {
        for (one, three) in solve(1, ply).iter().zip(&solve(3, ply)) {
            let (a, b) = (&one.fe, &three.fe);
            let d = [
                a.hoop_stretch - b.hoop_stretch,
                a.axial_stretch - b.axial_stretch,
                a.fibre_stretch - b.fibre_stretch,
                (a.twist_per_length - b.twist_per_length) * Params::standard().tube.radius,
            ];
            eprintln!(
                "{ply:?} {}°: one row against three {d:?}, three rows nonuniform {:.1e}",
                one.angle_deg, three.nonuniformity
            );
            assert!(
                d.iter().all(|x| x.abs() < 1e-10),
                "{ply:?} {}°: {d:?}",
                one.angle_deg
            );
            assert!(three.nonuniformity < 1e-10, "{three:?}");
        }
    }
}
