//! Gas in pneumatic structures: the enclosed volume over the scalar (its AD gradient and Hessian
//! are the follower load and its stiffness), the gas laws, and the sealed problem (the bordered
//! tangent is the Jacobian of its residual; a sealed balloon pumped full has no limit point).
use dualfem::exact::balloon::balloon_pressure;
use dualfem::gas::volume::{
    frustum_volume, frustum_volume_hessian, triangle_volume, triangle_volume_hessian,
};
use dualfem::gas::{Adiabatic, Chamber, ChamberError, GasError, GasLaw, Isothermal, Sealed};
use dualfem::material::Mooney;
use dualfem::membrane::pressure::{
    axisym_load, axisym_load_and_stiffness, triangle_load, triangle_load_and_stiffness,
};
use dualfem::mesh::Mesh;
use dualfem::model::{Dof, Model};
use dualfem::scenes::balloon;
use dualfem::solve::{load_control_from, Equilibrium, NewtonOptions};
use nalgebra::{DMatrix, DVector, SVector};

/// A pseudo-random number in [−1, 1) from an index (reproducible, no dependency).
fn wobble(i: usize) -> f64 {
    let x = ((i as f64 + 1.0) * 12.9898).sin() * 43758.5453;
    2.0 * (x - x.floor()) - 1.0
}

fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The largest difference between the sealed tangent at (u, λ) and central differences of the
/// residual (step h), and the largest tangent entry.
fn tangent_against_differences(sealed: &Sealed<f64>, u: &[f64], lambda: f64, h: f64) -> (f64, f64) {
    let n = u.len();
    let k = sealed.evaluate(u, lambda).unwrap().tangent.to_dense();
    let mut worst: f64 = 0.0;
    for j in 0..n {
        let (mut up, mut um) = (u.to_vec(), u.to_vec());
        up[j] += h;
        um[j] -= h;
        let (rp, rm) = (
            sealed.evaluate(&up, lambda).unwrap().residual,
            sealed.evaluate(&um, lambda).unwrap().residual,
        );
        for i in 0..n {
            worst = worst.max(((rp[i] - rm[i]) / (2.0 * h) - k[(i, j)]).abs());
        }
    }
    let scale = max_abs(
        (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .map(|(i, j)| k[(i, j)]),
    );
    (worst, scale)
}

/// The regular octahedron |x| + |y| + |z| ≤ 1, normals out.
fn octahedron() -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let nodes = vec![
        [1.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.0, -1.0],
    ];
    let tris = vec![
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    (nodes, tris)
}

/// Over a closed surface the AD gradient of V is the follower load at unit pressure and its AD
/// Hessian the load stiffness, assembled (element by element they differ), to round-off — on a
/// deformed octahedron of triangles and a deformed meridian of frusta from pole to pole. The
/// undeformed volumes are exact: 4/3 and the polygon of revolution's.
#[test]
fn volume_gradient_and_hessian_are_the_follower_load_and_its_stiffness() {
    let (nodes, tris) = octahedron();
    let volume = |x: &[f64]| -> f64 {
        tris.iter()
            .map(|t| triangle_volume::<f64, f64>(&SVector::from_fn(|i, _| x[3 * t[i / 3] + i % 3])))
            .sum()
    };
    let x0: Vec<f64> = nodes.iter().flatten().copied().collect();
    assert!((volume(&x0) - 4.0 / 3.0).abs() < 1e-15);
    let x: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.2 * wobble(i))
        .collect();
    let n = x.len();
    let (mut g, mut q) = (DVector::<f64>::zeros(n), DVector::<f64>::zeros(n));
    let (mut h, mut l) = (DMatrix::<f64>::zeros(n, n), DMatrix::<f64>::zeros(n, n));
    for t in &tris {
        let dofs: [usize; 9] = std::array::from_fn(|i| 3 * t[i / 3] + i % 3);
        let xe = SVector::<f64, 9>::from_fn(|i, _| x[dofs[i]]);
        let (_, ge, he) = triangle_volume_hessian(&xe);
        let (qe, le) = triangle_load_and_stiffness(1.0, &xe);
        assert_eq!(triangle_load(1.0, &xe), qe);
        for a in 0..9 {
            g[dofs[a]] += ge[a];
            q[dofs[a]] += qe[a];
            for b in 0..9 {
                h[(dofs[a], dofs[b])] += he[(a, b)];
                l[(dofs[a], dofs[b])] += le[(a, b)];
            }
        }
    }
    assert!((&g - &q).amax() <= 1e-14 * q.amax(), "{}", (&g - &q).amax());
    assert!((&h - &l).amax() <= 1e-14 * l.amax(), "{}", (&h - &l).amax());
    // element by element they differ: the sum is what agrees
    let xe = SVector::<f64, 9>::from_fn(|i, _| x[3 * tris[0][i / 3] + i % 3]);
    assert!((triangle_volume_hessian(&xe).1 - triangle_load(1.0, &xe)).amax() > 1e-3);
    // f32 goes through the same function
    let v32 = triangle_volume::<f32, f32>(&SVector::from_fn(|i, _| {
        x0[3 * tris[0][i / 3] + i % 3] as f32
    }));
    assert!((v32 - 1.0 / 6.0).abs() < 1e-7);

    // a meridian of frusta from pole (0, 1) to pole (0, −1), n = (−z′, r′) outward
    let m = 12;
    let pts: Vec<(f64, f64)> = (0..=m)
        .map(|i| {
            let th = std::f64::consts::PI * i as f64 / m as f64;
            (th.sin(), th.cos())
        })
        .collect();
    let xm: Vec<f64> = pts.iter().flat_map(|&(r, z)| [r, z]).collect();
    let vm: f64 = (0..m)
        .map(|e| frustum_volume::<f64, f64>(&SVector::from_fn(|i, _| xm[2 * e + i])))
        .sum();
    // the polygon of revolution: a sum of cones' frusta, π/3 Δz (r₀² + r₀r₁ + r₁²)
    let cones: f64 = (0..m)
        .map(|e| {
            let ((r0, z0), (r1, z1)) = (pts[e], pts[e + 1]);
            std::f64::consts::PI / 3.0 * (z0 - z1) * (r0 * r0 + r0 * r1 + r1 * r1)
        })
        .sum();
    assert!((vm - cones).abs() < 1e-14 * cones, "{vm} against {cones}");
    let xd: Vec<f64> = xm
        .iter()
        .enumerate()
        .map(|(i, v)| {
            // the poles stay on the axis
            if i % 2 == 0 && (i == 0 || i == 2 * m) {
                *v
            } else {
                v + 0.05 * wobble(i + 100)
            }
        })
        .collect();
    let nm = xd.len();
    let (mut g, mut q) = (DVector::<f64>::zeros(nm), DVector::<f64>::zeros(nm));
    let (mut h, mut l) = (DMatrix::<f64>::zeros(nm, nm), DMatrix::<f64>::zeros(nm, nm));
    for e in 0..m {
        let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
        let xe = SVector::<f64, 4>::from_fn(|i, _| xd[dofs[i]]);
        let (_, ge, he) = frustum_volume_hessian(&xe);
        let (qe, le) = axisym_load_and_stiffness(1.0, &xe);
        assert_eq!(axisym_load(1.0, &xe), qe);
        for a in 0..4 {
            g[dofs[a]] += ge[a];
            q[dofs[a]] += qe[a];
            for b in 0..4 {
                h[(dofs[a], dofs[b])] += he[(a, b)];
                l[(dofs[a], dofs[b])] += le[(a, b)];
            }
        }
    }
    // the pole's radial entries aside (the poles are held on the axis; there the two differ by
    // the closing term of a surface that is closed only with r = 0)
    let interior = |i: usize| !(i == 0 || i == 2 * m);
    let dg = max_abs((0..nm).filter(|&i| interior(i)).map(|i| g[i] - q[i]));
    assert!(dg <= 1e-13 * q.amax(), "{dg}");
    let dh = max_abs(
        (0..nm)
            .filter(|&i| interior(i))
            .flat_map(|i| (0..nm).filter(|&j| interior(j)).map(move |j| (i, j)))
            .map(|(i, j)| h[(i, j)] - l[(i, j)]),
    );
    assert!(dh <= 1e-13 * l.amax(), "{dh}");
}

/// The laws' derivatives against central differences, their inverse, and bad constants.
#[test]
fn gas_laws_are_consistent_and_refuse_bad_constants() {
    let laws: [Box<dyn GasLaw>; 2] = [
        Box::new(Isothermal::new(1.0332).unwrap()),
        Box::new(Adiabatic::new(1.0332, 1.4).unwrap()),
    ];
    for law in &laws {
        let (p, n) = (1.7, 250.0);
        let (v, dv_dp, dv_dn) = law.volume(p, n);
        let h = 1e-5;
        let fd_p = (law.volume(p + h, n).0 - law.volume(p - h, n).0) / (2.0 * h);
        let fd_n = (law.volume(p, n + h).0 - law.volume(p, n - h).0) / (2.0 * h);
        assert!((dv_dp - fd_p).abs() <= 1e-8 * fd_p.abs());
        assert!((dv_dn - fd_n).abs() <= 1e-8 * fd_n.abs());
        assert!((law.pressure(v, n) - p).abs() <= 1e-14 * p);
        // the free-air volume at ambient pressure is the amount
        assert!((law.volume(law.ambient(), n).0 - n).abs() <= 1e-13 * n);
    }
    assert!(matches!(
        Isothermal::new(0.0),
        Err(GasError::NotPositive { .. })
    ));
    assert!(matches!(
        Adiabatic::new(1.0, f64::NAN),
        Err(GasError::NotPositive { .. })
    ));
    let iso = Isothermal::new(1.0).unwrap();
    assert!(matches!(
        Chamber::new("c", "all", iso, -1.0),
        Err(ChamberError::Gas { .. })
    ));
}

fn sealed_balloon(elements: usize, law: impl GasLaw + 'static, ratio: f64) -> (Sealed<f64>, usize) {
    let p = balloon::Params {
        elements,
        ..balloon::Params::standard()
    };
    let (problem, equator) =
        balloon::problem::<f64, _>(&p, Mooney::new(p.c1, p.c2).unwrap(), 0.0).unwrap();
    let v0 = problem.volume("all", &vec![0.0; problem.n()], 0.0).unwrap();
    let chamber = Chamber::new("gas", "all", law, ratio * v0).unwrap();
    (Sealed::new(problem, vec![chamber]).unwrap(), equator)
}

/// The sealed balloon's bordered tangent is the Jacobian of its residual (central differences,
/// 1e-6 relative, on random inflated states, isothermal and adiabatic), symmetric, and its load
/// vector is −∂R/∂λ; the gas row reads the law: at rest with the amount that fills the reference
/// volume, the residual vanishes.
#[test]
fn a_sealed_balloon_tangent_is_the_jacobian_of_its_residual() {
    let laws: [(&str, Box<dyn Fn() -> Box<dyn GasLaw>>); 2] = [
        (
            "isothermal",
            Box::new(|| Box::new(Isothermal::new(1.0332).unwrap())),
        ),
        (
            "adiabatic",
            Box::new(|| Box::new(Adiabatic::new(1.0332, 1.4).unwrap())),
        ),
    ];
    for (name, law) in laws {
        struct Boxed(Box<dyn GasLaw>);
        impl GasLaw for Boxed {
            fn ambient(&self) -> f64 {
                self.0.ambient()
            }
            fn volume(&self, p: f64, n: f64) -> (f64, f64, f64) {
                self.0.volume(p, n)
            }
            fn pressure(&self, v: f64, n: f64) -> f64 {
                self.0.pressure(v, n)
            }
        }
        let (sealed, _) = sealed_balloon(6, Boxed(law()), 3.0);
        let lambda = 1.0 / 3.0;
        let rest = sealed.rest_state(lambda);
        let r0 = sealed.evaluate(&rest, lambda).unwrap().residual;
        assert!(max_abs(r0.iter().copied()) < 1e-12, "{name}: {r0:?}");
        let u: Vec<f64> = rest
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.3 + 0.2 * wobble(i))
            .collect();
        let ev = sealed.evaluate(&u, lambda).unwrap();
        assert_eq!(ev.bordered, 1);
        assert!(ev.is_symmetric(), "{name}");
        let n = u.len();
        let h = 1e-6;
        let (worst, scale) = tangent_against_differences(&sealed, &u, lambda, h);
        assert!(worst <= 1e-6 * scale, "{name}: {worst} of {scale}");
        let (rp, rm) = (
            sealed.evaluate(&u, lambda + h).unwrap().residual,
            sealed.evaluate(&u, lambda - h).unwrap().residual,
        );
        let dq = max_abs((0..n).map(|i| ev.load[i] + (rp[i] - rm[i]) / (2.0 * h)));
        assert!(
            dq <= 1e-6 * max_abs(ev.load.iter().copied()),
            "{name}: q {dq}"
        );
    }
}

/// A sealed balloon pumped with an isothermal gas from V_air/V₀ = 1 to 60 never snaps: the
/// stretch grows with the amount through the pressure maximum (stretch ≈ 1.38 neo-Hookean,
/// here Mooney), the tangent with its gas stays positive definite (0 negative eigenvalues at
/// every step), and each state is the closed form's — the amount that holds the sphere at the
/// FE stretch, V_air/V₀ = (p(λ) + p_a) λ³ / p_a with p(λ) the balloon's pressure, to 2e-3 (the
/// FE pressure of 32 frusta against the sphere's).
#[test]
fn a_sealed_balloon_pumped_full_has_no_limit_point() {
    let p = balloon::Params::standard();
    let ambient = 1.0332;
    let ratio = 60.0;
    let (sealed, equator) = sealed_balloon(32, Isothermal::new(ambient).unwrap(), ratio);
    let start = 1.0 / ratio;
    let steps: Vec<f64> = (2..=60).map(|k| k as f64 / ratio).collect();
    let opts = NewtonOptions::for_precision::<f64>();
    let path = load_control_from(&sealed, sealed.rest_state(start), start, &steps, &opts).unwrap();
    let mut last_stretch = 1.0;
    let mut worst: f64 = 0.0;
    for step in &path.steps {
        let stretch = 1.0 + step.u[equator] / p.radius;
        assert!(stretch > last_stretch, "the stretch grows with the amount");
        last_stretch = stretch;
        assert_eq!(
            step.negative_eigenvalues,
            Some(0),
            "stable at λ = {}",
            step.lambda
        );
        let pressure = sealed.pressure(0, &step.u);
        let exact_p = balloon_pressure(p.c1, p.c2, p.radius, p.thickness, stretch);
        let exact_ratio = (exact_p + ambient) * stretch.powi(3) / ambient;
        worst = worst.max((step.lambda * ratio - exact_ratio).abs() / exact_ratio);
        assert!(
            (pressure - exact_p).abs() <= 2e-3 * exact_p,
            "p {pressure} against {exact_p} at stretch {stretch}"
        );
    }
    assert!(worst <= 2e-3, "amount off the closed form by {worst}");
    // past the pressure maximum of the pressure-controlled balloon
    assert!(last_stretch > 2.0, "{last_stretch}");
}

/// Chambers that bound no definite volume are typed errors, as are a state of the wrong length
/// and a gas pressure below vacuum.
#[test]
fn bad_chambers_are_typed_errors() {
    let p = balloon::Params {
        elements: 4,
        ..balloon::Params::standard()
    };
    let iso = || Isothermal::new(1.0332).unwrap();
    // an amount given as a mass: m R T / p_a of free air; bad constants are typed
    let air = Chamber::of_mass("gas", "all", iso(), 2.0, 3.0, 4.0).unwrap();
    assert!((air.amount() - 24.0 / 1.0332).abs() <= 1e-12);
    for (m, r, t) in [(0.0, 3.0, 4.0), (2.0, -1.0, 4.0), (2.0, 3.0, f64::NAN)] {
        assert!(matches!(
            Chamber::of_mass("gas", "all", iso(), m, r, t),
            Err(ChamberError::Gas {
                source: GasError::NotPositive { .. },
                ..
            })
        ));
    }
    // the equator free in z: the half balloon is open there
    let mesh = balloon::meridian::<f64>(&p).unwrap();
    let open = Model::builder(&mesh)
        .membrane(
            "balloon",
            "all",
            Mooney::new(p.c1, p.c2).unwrap(),
            p.thickness,
        )
        .fix("axis", &[Dof::R])
        .fix("axis", &[Dof::Z])
        .build()
        .unwrap();
    let chamber = Chamber::new("gas", "all", iso(), 100.0).unwrap();
    assert!(matches!(
        Sealed::new(open, vec![chamber.clone()]),
        Err(ChamberError::Open { node: 4, .. })
    ));
    // the meridian run from the equator to the pole: the normals point in
    let points: Vec<(f64, f64)> = (0..=4)
        .map(|i| {
            let th = std::f64::consts::FRAC_PI_2 * (4 - i) as f64 / 4.0;
            (10.0 * th.sin(), 10.0 * th.cos())
        })
        .collect();
    let mut reversed = Mesh::<f64>::meridian(&points).unwrap();
    reversed.add_node_set("pole", vec![4]).unwrap();
    reversed.add_node_set("equator", vec![0]).unwrap();
    let inward = Model::builder(&reversed)
        .membrane(
            "balloon",
            "all",
            Mooney::new(p.c1, p.c2).unwrap(),
            p.thickness,
        )
        .fix("pole", &[Dof::R])
        .fix("equator", &[Dof::Z])
        .build()
        .unwrap();
    assert!(matches!(
        Sealed::new(inward, vec![chamber.clone()]),
        Err(ChamberError::Volume { .. })
    ));
    let (problem, _) =
        balloon::problem::<f64, _>(&p, Mooney::new(p.c1, p.c2).unwrap(), 0.0).unwrap();
    let missing = Chamber::new("gas", "no such set", iso(), 100.0).unwrap();
    assert!(matches!(
        Sealed::new(problem, vec![missing]),
        Err(ChamberError::Surface { .. })
    ));
    let (sealed, _) = sealed_balloon(4, iso(), 2.0);
    assert!(matches!(
        sealed.evaluate(&[0.0; 3], 1.0),
        Err(ChamberError::Unknowns { .. })
    ));
    let mut vacuum = sealed.rest_state(1.0);
    *vacuum.last_mut().unwrap() = -1e3;
    assert!(matches!(
        sealed.evaluate(&vacuum, 1.0),
        Err(ChamberError::Vacuum { .. })
    ));
}

/// The gas_balloon scene (issue 20, item 5) against the closed forms of
/// `exact::sealed_balloon`: the amount-controlled path stable throughout (no negative
/// eigenvalue) with stretch and pressure at each amount within 2e-3 of the closed form's; the
/// breathing ω² with the gas isothermal and adiabatic within 2e-3 of (λ²p′ + 3κλp_abs)/(ρHR),
/// with the pressure held within 2e-3 of its value at rest (it passes through zero at p_max),
/// each chosen mode the one of largest overlap with the uniform expansion (≥ 0.5: see the
/// crossings below); the pressure-controlled path stops at p_max (its last state at 0.9995 p_max
/// within 0.5 % of p_max, its ω² there below 2 % of ω² at rest), and the step to 1.02 p_max does
/// not converge to a state of that branch.
#[test]
fn the_sealed_balloon_breathes_as_the_closed_form() {
    use dualfem::scenes::gas_balloon::{self, Params};
    let p = Params::standard();
    let o = gas_balloon::run(&p).unwrap();
    let e = p.exact();
    let held_scale = e.breathing_omega2(1.0, 0.0);
    assert_eq!(o.gas.len(), p.gas_steps + 1);
    assert_eq!(o.gas[0].v_air_ratio, 1.0);
    assert_eq!(o.gas[0].stretch, 1.0);
    assert!((o.gas.last().unwrap().v_air_ratio - 60.0).abs() < 1e-9);
    for s in &o.gas {
        assert_eq!(
            s.negative_eigenvalues,
            Some(0),
            "stable at {}",
            s.v_air_ratio
        );
        let l = e.stretch_at(s.v_air_ratio).unwrap();
        assert!(
            (s.stretch - l).abs() <= 2e-3 * (l - 1.0).max(1e-2),
            "{} {l}",
            s.stretch
        );
        assert!((s.pressure - e.pressure(l)).abs() <= 2e-3 * e.pressure(l));
        for (&(gas, w2), &overlap) in s.omega2.iter().zip(&s.overlap) {
            // near a crossing with a volume-preserving mode of nearly the same ω² the two
            // share the breathing (down to 0.74 at V_air/V0 = 49, adiabatic): the one chosen
            // carries most of it
            assert!(
                overlap >= 0.5,
                "{gas} at {}: overlap {overlap}",
                s.v_air_ratio
            );
            let (exact, scale) = match gas {
                "isothermal" => (e.breathing_omega2(s.stretch, 1.0), None),
                "adiabatic" => (e.breathing_omega2(s.stretch, p.gamma), None),
                "none" => (e.breathing_omega2(s.stretch, 0.0), Some(held_scale)),
                other => panic!("{other}"),
            };
            let scale = scale.unwrap_or(exact);
            assert!(
                (w2 - exact).abs() <= 2e-3 * scale,
                "{gas} at V_air/V0 = {}: {w2} against {exact}",
                s.v_air_ratio
            );
        }
    }
    // the held breathing changes sign at p_max, where the gas path goes on stable
    let held: Vec<f64> = o.gas.iter().map(|s| s.omega2[2].1).collect();
    assert!(held.first().unwrap() > &0.0 && held.iter().any(|&w| w < 0.0));
    let b = &p.balloon;
    let (_, p_max) =
        dualfem::exact::balloon::balloon_pressure_maximum(b.c1, b.c2, b.radius, b.thickness)
            .unwrap();
    let top = o.pressure.last().unwrap();
    assert!(
        (top.pressure - p_max).abs() <= 5e-3 * p_max,
        "{}",
        top.pressure
    );
    // at 0.9995 p_max, ω² ∝ √(p_max − p) is down to 1.6 % of its value at rest
    assert!(top.omega2[0].1 > 0.0 && top.omega2[0].1 <= 2e-2 * held_scale);
    assert!(o.pressure_stop.is_some(), "a step past p_max is the snap");
    for s in &o.pressure {
        let exact = e.breathing_omega2(s.stretch, 0.0);
        assert!((s.omega2[0].1 - exact).abs() <= 2e-3 * held_scale);
    }
}

/// The gas terms a vibration uses are the Schur complement of the bordered tangent: with the
/// chamber's own law, K + c g gᵀ = K_uu − K_uπ K_ππ⁻¹ K_πu entry by entry (1e-12 of the largest);
/// isothermal, `Polytropic(1)` gives the same c; `Held` no term. The Arnoldi route's Woodbury
/// solve gives the dense route's modes nearest a shift (1e-9), breathing mode included.
#[test]
fn the_gas_stiffness_of_a_vibration_is_the_schur_complement_of_the_bordered_tangent() {
    use dualfem::dynamics::{dense_modes_with, shift_invert_modes_with, EigenOptions};
    use dualfem::gas::Response;
    let ambient = 1.0332;
    let (sealed, _) = sealed_balloon(32, Isothermal::new(ambient).unwrap(), 20.0);
    let start = 1.0 / 20.0;
    let steps: Vec<f64> = (2..=8).map(|k| k as f64 / 20.0).collect();
    let opts = NewtonOptions::for_precision::<f64>();
    let path = load_control_from(&sealed, sealed.rest_state(start), start, &steps, &opts).unwrap();
    let state = path.steps.last().unwrap();
    let (u, lambda) = (&state.u, state.lambda);
    let n = sealed.problem().n();
    let ev = sealed.evaluate(u, lambda).unwrap();
    let full = ev.tangent.to_dense();
    let (k, terms) = sealed.vibration(u, lambda, Response::Law).unwrap();
    assert_eq!(terms.len(), 1);
    let k = k.to_dense();
    let mut worst: f64 = 0.0;
    let mut largest: f64 = 0.0;
    for i in 0..n {
        for j in 0..n {
            let schur = full[(i, j)] - full[(i, n)] * full[(n, j)] / full[(n, n)];
            let ours = k[(i, j)] + terms[0].coefficient * terms[0].vector[i] * terms[0].vector[j];
            worst = worst.max((schur - ours).abs());
            largest = largest.max(schur.abs());
        }
    }
    assert!(worst <= 1e-12 * largest, "{worst} of {largest}");
    let (_, iso) = sealed
        .vibration(u, lambda, Response::Polytropic(1.0))
        .unwrap();
    assert!((iso[0].coefficient - terms[0].coefficient).abs() <= 1e-10 * terms[0].coefficient);
    let (_, none) = sealed.vibration(u, lambda, Response::Held).unwrap();
    assert!(none.is_empty());
    // Woodbury against dense, about a shift near the breathing mode
    let (k, terms) = sealed
        .vibration(u, lambda, Response::Polytropic(1.4))
        .unwrap();
    let m = sealed
        .problem()
        .mass(1e-6, sealed.displacements(u), lambda)
        .unwrap();
    let all = dense_modes_with(&k, &terms, &m, &EigenOptions::new(n)).unwrap();
    // the breathing mode: the one that changes the volume most, g·φ
    let g = &terms[0].vector;
    let volume_change = |shape: &[f64]| shape.iter().zip(g).map(|(a, b)| a * b).sum::<f64>().abs();
    let breathing = all
        .modes
        .iter()
        .max_by(|a, b| volume_change(&a.shape).total_cmp(&volume_change(&b.shape)))
        .unwrap()
        .omega2;
    let near = EigenOptions {
        shift: Some(0.99 * breathing),
        ..EigenOptions::new(3)
    };
    let arnoldi = shift_invert_modes_with(&k, &terms, &m, &near).unwrap();
    assert!(arnoldi
        .modes
        .iter()
        .any(|md| (md.omega2 - breathing).abs() <= 1e-9 * breathing));
    for md in &arnoldi.modes {
        let closest = all
            .modes
            .iter()
            .map(|d| (d.omega2 - md.omega2).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(
            closest <= 1e-9 * md.omega2.abs(),
            "{} off by {closest}",
            md.omega2
        );
    }
    // without the terms the same shift finds other modes: the terms act
    let plain = shift_invert_modes_with(&k, &[], &m, &near).unwrap();
    assert!(plain
        .modes
        .iter()
        .zip(&arnoldi.modes)
        .any(|(a, b)| (a.omega2 - b.omega2).abs() > 1e-6 * b.omega2.abs()));
}

/// The §6.4 disk sealed on its base (issue 20, item 7): with the gas response `Held` its modes
/// are today's pressure-held ones (1e-9); the gas adds a positive rank-one stiffness, so by
/// Cauchy interlacing each sealed ω lies between the held ω of its own index and the next
/// (the axisymmetric modes all pump volume, and a stiff gas pushes each up to the next), and
/// the adiabatic ω are above the isothermal ones. A flat chamber (zero volume at rest) seals.
#[test]
fn the_sealed_disk_interlaces_the_held_modes() {
    use dualfem::scenes::modes::{inflated_disk_axisym, InflatedParams};
    use dualfem::scenes::sealed_disk::sealed_disk_modes;
    let ip = InflatedParams {
        variants: false,
        ..InflatedParams::standard()
    };
    let sealed = sealed_disk_modes(&ip, 100, 1.0332, 1.4).unwrap();
    let held = inflated_disk_axisym::<f64>(&ip, 100).unwrap();
    for (s, h) in sealed.iter().zip(&held.pressures) {
        assert_eq!(s.pressure, h.pressure);
        assert!(s.volume > 0.0);
        let by = |name: &str| &s.omega.iter().find(|(g, _)| *g == name).unwrap().1;
        let (none, iso, adi) = (by("none"), by("isothermal"), by("adiabatic"));
        for (a, b) in none.iter().zip(&h.omega) {
            assert!((a - b).abs() <= 1e-9 * b, "held {a} against {b}");
        }
        for i in 0..none.len() {
            let slack = 1e-9 * none[i];
            assert!(iso[i] >= none[i] - slack && adi[i] >= iso[i] - slack);
            if i + 1 < none.len() {
                assert!(
                    adi[i] <= none[i + 1] + slack,
                    "mode {i}: {} > {}",
                    adi[i],
                    none[i + 1]
                );
            }
        }
        // the lowest mode pumps volume: the gas stiffens it by more than 30 %
        assert!(iso[0] > 1.3 * none[0], "{} {}", iso[0], none[0]);
    }
}

/// Sealing needs one pressure per chamber and a state of the structure's length.
#[test]
fn sealing_at_a_state_checks_its_lengths() {
    let (mut sealed, _) = sealed_balloon(8, Isothermal::new(1.0332).unwrap(), 2.0);
    let n = sealed.problem().n();
    assert!(matches!(
        sealed.seal_at(&vec![0.0; n], 0.0, &[]),
        Err(ChamberError::Unknowns { .. })
    ));
    assert!(matches!(
        sealed.seal_at(&vec![0.0; n + 1], 0.0, &[0.01]),
        Err(ChamberError::Unknowns { .. })
    ));
    assert!(matches!(
        sealed.seal_at(&vec![0.0; n], 0.0, &[-2.0]),
        Err(ChamberError::Vacuum { .. })
    ));
    let u = sealed.seal_at(&vec![0.0; n], 0.0, &[0.0]).unwrap();
    assert_eq!(u.len(), n + 1);
    // a combination control of weights of the wrong length stops before any step
    let e = dualfem::solve::combination_control_from(
        &sealed,
        u.clone(),
        0.0,
        &[1.0],
        &[0.1],
        &NewtonOptions::for_precision::<f64>(),
    )
    .unwrap_err();
    assert!(e.converged.steps.is_empty());
    assert!((sealed.pressure(0, &u)).abs() <= 1e-15);
}

/// The twin balloons (issue 20, item 6): the symmetric path by plain continuation converges on
/// every state, stable (0 negative eigenvalues) up to the pressure maximum and unstable (1) past
/// it, with no limit point in the amount; the change of inertia, bisected, lies at the closed
/// form's λ_max to 1e-4 in stretch and 1e-4 in amount; the branch traced from it along the
/// tangent's eigenvector is asymmetric (one balloon grows, the other shrinks), stable, and on
/// the closed form of equal pressures: at each larger stretch the smaller one within 2e-3 of
/// its stretch above 1, the pressure and the amount within 2e-3.
#[test]
fn the_twin_balloons_bifurcate_at_the_pressure_maximum() {
    use dualfem::scenes::{gas_balloon, twin_balloons};
    let p = twin_balloons::Params::standard();
    let o = twin_balloons::run(&p).unwrap();
    let e = gas_balloon::Params::standard().exact();
    let b = &p.balloon;
    let (l_max, _) =
        dualfem::exact::balloon::balloon_pressure_maximum(b.c1, b.c2, b.radius, b.thickness)
            .unwrap();
    for w in o.symmetric.windows(2) {
        assert!(w[1].v_air_ratio > w[0].v_air_ratio && w[1].stretch_1 > w[0].stretch_1);
    }
    for s in &o.symmetric {
        assert!((s.stretch_1 - s.stretch_2).abs() <= 1e-9);
        let expected = if s.stretch_1 < l_max { 0 } else { 1 };
        assert_eq!(s.negative_eigenvalues, Some(expected), "at {}", s.stretch_1);
        assert_eq!(
            e.twin_negative_eigenvalues(s.stretch_1, s.stretch_2),
            expected
        );
    }
    let f = &o.bifurcation;
    assert!((f.stretch_1 - l_max).abs() <= 1e-4, "{}", f.stretch_1);
    let ratio = e.free_air_ratio(l_max);
    assert!(
        (f.v_air_ratio - ratio).abs() <= 1e-4 * ratio,
        "{}",
        f.v_air_ratio
    );
    assert!(o.branch_stop.is_none());
    assert!(o.asymmetric.len() >= p.branch_steps / 2);
    assert!(o.asymmetric.last().unwrap().stretch_2 >= p.branch_stretch);
    for s in &o.asymmetric {
        assert!(s.stretch_2 > l_max && s.stretch_1 < l_max);
        assert_eq!(s.negative_eigenvalues, Some(0));
        let (small, pressure, ratio) = e.twin_asymmetric(s.stretch_2).unwrap();
        assert_eq!(e.twin_negative_eigenvalues(small, s.stretch_2), 0);
        assert!(
            (s.stretch_1 - small).abs() <= 2e-3 * (small - 1.0),
            "{} against {small}",
            s.stretch_1
        );
        assert!((s.pressure - pressure).abs() <= 2e-3 * pressure);
        assert!(
            (s.v_air_ratio - ratio).abs() <= 2e-3 * ratio,
            "{} against {ratio}",
            s.v_air_ratio
        );
    }
}

/// A chamber over cells that no part stiffens (here half the meridian has no membrane): the
/// gas's load stiffness lands outside the structure's pattern, the tangent is assembled through
/// triplets instead, and is still the Jacobian of the residual (central differences, 1e-6).
#[test]
fn a_chamber_beyond_the_structure_pattern_still_has_the_jacobian_as_tangent() {
    let p = balloon::Params {
        elements: 6,
        ..balloon::Params::standard()
    };
    let mut mesh = balloon::meridian::<f64>(&p).unwrap();
    mesh.add_cell_set("cap", dualfem::mesh::CellKind::Segment, vec![0, 1, 2])
        .unwrap();
    let problem = Model::builder(&mesh)
        .membrane("cap", "cap", Mooney::new(p.c1, p.c2).unwrap(), p.thickness)
        .fix("axis", &[Dof::R])
        .fix("end", &[Dof::Z])
        .build()
        .unwrap();
    let v0 = problem.volume("all", &vec![0.0; problem.n()], 0.0).unwrap();
    let chamber = Chamber::new("gas", "all", Isothermal::new(1.0332).unwrap(), 2.0 * v0).unwrap();
    let sealed = Sealed::new(problem, vec![chamber]).unwrap();
    let lambda = 0.5;
    let u: Vec<f64> = sealed
        .rest_state(lambda)
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.2 + 0.1 * wobble(i))
        .collect();
    let (worst, scale) = tangent_against_differences(&sealed, &u, lambda, 1e-6);
    assert!(worst <= 1e-6 * scale, "{worst} of {scale}");
}

/// A chamber is one more item of the model builder: `.chamber(c).build()` gives the same sealed
/// problem as `Sealed::new(built, chambers)`, and a bad model under it is a typed error.
#[test]
fn a_chamber_is_an_item_of_the_model_builder() {
    use dualfem::gas::WithChambers;
    let p = balloon::Params {
        elements: 8,
        ..balloon::Params::standard()
    };
    let mesh = balloon::meridian::<f64>(&p).unwrap();
    let pose = || {
        Model::builder(&mesh)
            .membrane("skin", "all", Mooney::new(p.c1, p.c2).unwrap(), p.thickness)
            .fix("axis", &[Dof::R])
            .fix("end", &[Dof::Z])
    };
    let gas = || Chamber::new("gas", "all", Isothermal::new(1.0332).unwrap(), 3000.0).unwrap();
    let built = pose().chamber(gas()).build().unwrap();
    let by_hand = Sealed::new(pose().build().unwrap(), vec![gas()]).unwrap();
    let u = built.rest_state(0.7);
    assert_eq!(u, by_hand.rest_state(0.7));
    assert_eq!(
        built.evaluate(&u, 0.7).unwrap().residual,
        by_hand.evaluate(&u, 0.7).unwrap().residual
    );
    let missing = pose().fix("nowhere", &[Dof::R]).chamber(gas()).build();
    assert!(matches!(missing, Err(ChamberError::Build(_))));
    let two = pose().chamber(gas()).chamber(gas()).build().unwrap();
    assert_eq!(two.n(), built.n() + 1);
}

/// The bordered tangent factored by the Schur complement of its border is the bordered
/// tangent factored whole (the default): on the sealed balloon uniformly stretched to s = 0.9 … 2.5
/// (both sides of the pressure maximum, s ≈ 1.44; at s = 0.9 the membrane is compressed and
/// the tangent has negative eigenvalues), at gas pressures off equilibrium, the same inertia
/// and the same solution to 1e-9 relative; and the Schur route factors the structure's block
/// alone (`Factorization::Schur`).
#[test]
fn the_schur_complement_factor_is_the_whole_bordered_factor() {
    use dualfem::solve::linear::{Bordering, Factorization, LinearSolver};
    let (sealed, _) = sealed_balloon(16, Isothermal::new(1.0332).unwrap(), 20.0);
    let problem = sealed.problem();
    let n = problem.n();
    let reference = problem.positions(&vec![0.0; n], 0.0);
    let free = &problem.dofs().free;
    let mut seen = [false; 2];
    for (stretch, pressure) in [
        (0.9, 0.01),
        (1.2, 0.03),
        (1.4, 0.06),
        (1.6, 0.065),
        (2.5, 0.05),
    ] {
        let mut u: Vec<f64> = free
            .iter()
            .map(|&d| (stretch - 1.0) * reference[d])
            .collect();
        let mut unit = vec![0.0; n + 1];
        unit[n] = 1.0;
        u.push(pressure / sealed.pressure(0, &unit));
        let ev = sealed.evaluate(&u, 1.0).unwrap();
        let rhs: Vec<f64> = (0..=n).map(|i| 1.0 + wobble(i)).collect();
        let mut schur = LinearSolver::new().with_bordering(Bordering::Schur);
        let mut whole = LinearSolver::new();
        let fs = schur.factor_tangent(&ev).unwrap();
        let fw = whole.factor_tangent(&ev).unwrap();
        assert_eq!(fs.kind(), Factorization::Schur, "at stretch {stretch}");
        assert_eq!(fw.kind(), Factorization::Ldlt);
        let (is, iw) = (fs.inertia.unwrap(), fw.inertia.unwrap());
        assert_eq!(is, iw, "at stretch {stretch}");
        seen[ev.negative_eigenvalues(is.negative).min(1)] = true;
        let (xs, xw) = (fs.solve(&rhs).unwrap(), fw.solve(&rhs).unwrap());
        let diff = max_abs(xs.iter().zip(&xw).map(|(a, b)| a - b));
        assert!(
            diff <= 1e-9 * max_abs(xw.iter().copied()),
            "at stretch {stretch}: {diff}"
        );
    }
    assert_eq!(
        seen,
        [true, true],
        "states on both sides of the pressure maximum"
    );
}

/// The gas's part of the sealed residual through the verification harness: on a balloon of
/// three frusta, R_u = −p ∂V/∂u and R_π = −s (V(x) − V_gas(p_abs, n)), written here over dual
/// numbers from the crate's frustum volume and follower load (the law's V_gas enters by its own
/// derivative ∂V_gas/∂p, the chain rule of AD for a function given with its derivative),
/// against the production evaluation less the structure's (the structure's kernels are checked
/// by the harness in tests/verify.rs): residual and bordered tangent equal AD to 1e-10 and
/// central differences to 1e-6, on 12 states sampled about an inflated sphere (stretch 1.5,
/// each displacement ±0.3 cm, pressure ±30 %).
#[test]
fn the_gas_residual_and_its_tangent_pass_the_verification_harness() {
    use dualfem::verify::{Check, States};
    use num_dual::{DualSVec64, DualVec};
    const N: usize = 7;
    let law = Isothermal::new(1.0332).unwrap();
    let (sealed, _) = sealed_balloon(3, law, 5.0);
    let problem = sealed.problem();
    let n = problem.n();
    assert_eq!(n + 1, N, "three frusta: six free dofs and the pressure");
    let lambda = 1.0;
    let reference = problem.positions(&vec![0.0; n], 0.0);
    let free = problem.dofs().free.clone();
    let mut unit = vec![0.0; N];
    unit[n] = 1.0;
    let s = sealed.pressure(0, &unit);
    let v0 = sealed.volume(0, &[0.0; N], 0.0);
    let amount = 5.0 * v0 * lambda;
    // the gas residual over dual numbers, from x = X + u at the free dofs
    let gas = |w: SVector<DualSVec64<N>, N>| -> SVector<DualSVec64<N>, N> {
        let mut x: Vec<DualSVec64<N>> = reference.iter().map(|&v| DualVec::from_re(v)).collect();
        for (i, &d) in free.iter().enumerate() {
            x[d] += w[i];
        }
        let p = w[n] * s;
        let mut out = SVector::<DualSVec64<N>, N>::zeros();
        let mut volume = DualVec::from_re(0.0);
        for e in 0..3 {
            let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            let xe = SVector::<DualSVec64<N>, 4>::from_fn(|i, _| x[dofs[i]]);
            volume += frustum_volume::<f64, _>(&xe);
            let q = axisym_load(1.0, &xe);
            for (a, &d) in dofs.iter().enumerate() {
                if let Some(i) = free.iter().position(|&f| f == d) {
                    out[i] -= p * q[a];
                }
            }
        }
        let (v_gas, dv_dp, _) = Isothermal::new(1.0332)
            .unwrap()
            .volume(p.re + 1.0332, amount);
        let v_gas = DualVec::new(v_gas, p.eps * dv_dp);
        out[n] = -(volume - v_gas) * s;
        out
    };
    // the production residual and tangent less the structure's
    let production = |w: &SVector<f64, N>| {
        let ev = sealed.evaluate(w.as_slice(), lambda).unwrap();
        let es = problem.evaluate(&w.as_slice()[..n], lambda).unwrap();
        let mut r = SVector::<f64, N>::from_column_slice(&ev.residual);
        let mut k = nalgebra::SMatrix::<f64, N, N>::zeros();
        for (tangent, sign) in [(&ev.tangent, 1.0), (&es.tangent, -1.0)] {
            let t = tangent.as_ref();
            for j in 0..t.ncols() {
                for p in t.col_ptr()[j]..t.col_ptr()[j + 1] {
                    k[(t.row_idx()[p], j)] += sign * t.val()[p];
                }
            }
        }
        for i in 0..n {
            r[i] -= es.residual[i];
        }
        (r, k)
    };
    let mut centre = SVector::<f64, N>::zeros();
    for (i, &d) in free.iter().enumerate() {
        centre[i] = 0.5 * reference[d];
    }
    centre[n] = 0.04 / s;
    let mut amplitude = SVector::<f64, N>::repeat(0.3);
    amplitude[n] = 0.3 * centre[n];
    let report = Check::residual(gas)
        .name("sealed gas")
        .candidate("production", production)
        .states(States::perturb(centre, amplitude))
        .count(12)
        .run();
    assert!(report.passed(), "{report}");
}

/// A prescribed displacement that ramps with λ on the chamber's surface (the balloon's pole
/// pushed in along the axis) changes the volume and the gas's load with λ: the load vector is
/// still −∂R/∂λ (central differences, 1e-6), for a sealed amount and for one pumped in.
#[test]
fn a_ramped_displacement_on_the_surface_enters_the_gas_load() {
    use dualfem::gas::WithChambers;
    let p = balloon::Params {
        elements: 8,
        ..balloon::Params::standard()
    };
    let mesh = balloon::meridian::<f64>(&p).unwrap();
    for sealed_amount in [true, false] {
        let gas = Chamber::new("gas", "all", Isothermal::new(1.0332).unwrap(), 6000.0).unwrap();
        let gas = if sealed_amount { gas.sealed() } else { gas };
        let sys = Model::builder(&mesh)
            .membrane("skin", "all", Mooney::new(p.c1, p.c2).unwrap(), p.thickness)
            .fix("axis", &[Dof::R])
            .fix("end", &[Dof::Z])
            .prescribe("axis", Dof::Z, -2.0)
            .chamber(gas)
            .build()
            .unwrap();
        let lambda = 0.6;
        let u: Vec<f64> = sys
            .rest_state(lambda)
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.4 + 0.2 * wobble(i))
            .collect();
        let ev = sys.evaluate(&u, lambda).unwrap();
        let h = 1e-6;
        let (rp, rm) = (
            sys.evaluate(&u, lambda + h).unwrap().residual,
            sys.evaluate(&u, lambda - h).unwrap().residual,
        );
        let n = u.len();
        let dq = max_abs((0..n).map(|i| ev.load[i] + (rp[i] - rm[i]) / (2.0 * h)));
        let scale = max_abs(ev.load.iter().copied());
        assert!(
            dq <= 1e-6 * scale,
            "sealed {sealed_amount}: {dq} of {scale}"
        );
        // the gas row's load is not zero: the pushed pole changes the volume with λ
        assert!(ev.load[n - 1].abs() > 1e-3 * scale, "{}", ev.load[n - 1]);
    }
}

/// A large chamber (600 frusta) over the cells of the structure's one part is evaluated in the
/// part's element loop (its load and load stiffness written straight into the bordered
/// tangent); over a structure of two parts a separate pass over its cells adds them (the pass
/// the verification harness checks on the smaller balloons). Both give the same residual, load
/// and tangent (to round-off) at a state off equilibrium.
#[test]
fn a_chamber_in_the_element_loop_is_the_chamber_pass() {
    let p = balloon::Params {
        elements: 600,
        ..balloon::Params::standard()
    };
    let mut mesh = balloon::meridian::<f64>(&p).unwrap();
    mesh.add_cell_set("cap", dualfem::mesh::CellKind::Segment, vec![0, 1, 2])
        .unwrap();
    mesh.add_cell_set("rest", dualfem::mesh::CellKind::Segment, (3..600).collect())
        .unwrap();
    let law = || Mooney::new(p.c1, p.c2).unwrap();
    fn supports(b: dualfem::model::ModelBuilder<'_, f64>) -> dualfem::model::ModelBuilder<'_, f64> {
        b.fix("axis", &[Dof::R]).fix("end", &[Dof::Z])
    }
    let one = supports(Model::builder(&mesh).membrane("skin", "all", law(), p.thickness))
        .build()
        .unwrap();
    let two = supports(
        Model::builder(&mesh)
            .membrane("cap", "cap", law(), p.thickness)
            .membrane("rest", "rest", law(), p.thickness),
    )
    .build()
    .unwrap();
    let gas = || Chamber::new("gas", "all", Isothermal::new(1.0332).unwrap(), 3000.0).unwrap();
    let carried = Sealed::new(one, vec![gas()]).unwrap();
    let passed = Sealed::new(two, vec![gas()]).unwrap();
    let lambda = 0.6;
    let u: Vec<f64> = carried
        .rest_state(lambda)
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.2 + 0.1 * wobble(i))
        .collect();
    let (a, b) = (
        carried.evaluate(&u, lambda).unwrap(),
        passed.evaluate(&u, lambda).unwrap(),
    );
    let close = |x: &[f64], y: &[f64]| {
        let scale = max_abs(y.iter().copied());
        let worst = max_abs(x.iter().zip(y).map(|(p, q)| p - q));
        assert!(worst <= 1e-12 * scale, "{worst} of {scale}");
    };
    close(&a.residual, &b.residual);
    close(&a.load, &b.load);
    let dense = |k: &dualfem::solve::Tangent<f64>| {
        let mut d = vec![0.0; k.nrows() * k.ncols()];
        for j in 0..k.ncols() {
            let k = k.as_ref();
            for (&i, &v) in k.row_idx_of_col_raw(j).iter().zip(k.val_of_col(j)) {
                d[j * k.nrows() + i] += v;
            }
        }
        d
    };
    close(&dense(&a.tangent), &dense(&b.tangent));
}
