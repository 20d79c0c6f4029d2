//! AD = hand = finite differences, printed: every hand-derived kernel of the crate through the
//! public harness [`dualfem::verify::Check`], on 50 random deformed states each, then a summary
//! of the largest relative differences AD vs hand, AD vs FD and the FD error estimate.
//! `cargo run --release --example verify_tangents` (`-- --quiet` for the summary only)
use dualfem::material::{MembraneEnergy, Mooney, NeoHookean};
use dualfem::membrane::hand::*;
use dualfem::membrane::pressure::{axisym_load, triangle_load};
use dualfem::membrane::{Axisym2, Tri3};
use dualfem::scalar::Scalar;
use dualfem::shell::hand::{shell_kernel_hand, shell_pressure_hand, ShellNodeHand};
use dualfem::shell::pressure::shell_load;
use dualfem::shell::{LinearElastic, Shell4, ShellNode};
use dualfem::verify::{Check, Report, States};
use nalgebra::{Matrix2, SVector, Vector3};

const STATES: usize = 50;

fn c_of<T: Scalar<f64>>(e: &SVector<T, 3>) -> Matrix2<T> {
    Matrix2::new(T::one() + e[0] * 2.0, e[2], e[2], T::one() + e[1] * 2.0)
}

fn main() {
    let quiet = std::env::args().any(|a| a == "--quiet");
    let mut reports: Vec<(&str, Report)> = Vec::new();

    // membrane triangle, stretches 0.7 … 1.6, rotations up to 1 rad
    let x_ref = [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1.2, 0.1, 0.0),
        Vector3::new(0.2, 0.9, 0.1),
    ];
    let tri = Tri3::new(x_ref, 0.127).unwrap();
    let x0 = SVector::<f64, 9>::from_iterator(x_ref.iter().flatten().copied());
    let (c1, c2) = (1.75, 0.15);
    let mooney = Mooney::new(c1, c2).unwrap();
    let neo = NeoHookean::new(1.14).unwrap();
    // states are positions x; the kernels take (X, u = x − X)
    let positive =
        |x: &SVector<f64, 9>| dualfem::scalar::det2(&tri.right_cauchy_green(&x0, &(x - x0))) > 0.0;
    reports.push((
        "Mooney triangle (O&K Eq. 48)",
        Check::energy(|x| tri.energy(&mooney, &x0, &dualfem::verify::displacement(&x, &x0)))
            .name("Mooney triangle")
            .candidate("hand", |x| {
                let (_, f, k) =
                    mooney_triangle_hand(c1, c2, tri.thickness, tri.area, &tri.g, &x0, &(x - x0));
                (f, k)
            })
            .states(States::positions(x0, 3))
            .accept(positive)
            .count(STATES)
            .run(),
    ));
    reports.push((
        "neo-Hookean triangle (O&K Eq. 50)",
        Check::energy(|x| tri.energy(&neo, &x0, &dualfem::verify::displacement(&x, &x0)))
            .name("neo-Hookean triangle")
            .candidate("hand", |x| {
                let (_, f, k) = neo_hookean_triangle_hand(
                    1.14,
                    tri.thickness,
                    tri.area,
                    &tri.g,
                    &x0,
                    &(x - x0),
                );
                (f, k)
            })
            .states(States::positions(x0, 3))
            .accept(positive)
            .count(STATES)
            .run(),
    ));
    reports.push((
        "Mooney S, D (O&K Eqs. 40, 42)",
        Check::energy(|e| mooney.energy(&c_of(&e)))
            .name("Mooney S and D")
            .hand(
                |e| {
                    let s = mooney_stress_hand(c1, c2, &c_of(e));
                    SVector::from([s[(0, 0)], s[(1, 1)], s[(0, 1)]])
                },
                |e| mooney_material_tangent_hand(c1, c2, &c_of(e)),
            )
            .states(States::perturb(
                SVector::from([0.3, 0.2, 0.1]),
                SVector::from([0.35, 0.35, 0.3]),
            ))
            .accept(|e| dualfem::scalar::det2(&c_of(e)) > 0.1)
            .count(STATES)
            .run(),
    ));
    reports.push((
        "triangle follower pressure (O&K 87-96)",
        Check::residual(|x| triangle_load(0.1, &x))
            .name("triangle follower pressure")
            .candidate("hand", |x| pressure_triangle_hand(0.1, x))
            .states(States::positions(x0, 3))
            .count(STATES)
            .run(),
    ));

    // frustum
    let xf = SVector::<f64, 4>::new(1.2, 0.1, 2.3, -0.2);
    let frustum = Axisym2::new(xf, 0.02).unwrap();
    let frustum_states = || States::perturb(xf * 1.6, SVector::from_element(0.2));
    reports.push((
        "Mooney frustum",
        Check::energy(|x| frustum.energy(&mooney, &dualfem::verify::displacement(&x, &xf)))
            .name("Mooney frustum")
            .candidate("hand", |x| {
                let (_, f, k) = mooney_axisym_hand(c1, c2, 0.02, &xf, &(x - xf));
                (f, k)
            })
            .states(frustum_states())
            .count(STATES)
            .run(),
    ));
    reports.push((
        "frustum follower pressure",
        Check::residual(|x| axisym_load(0.05, &x))
            .name("frustum follower pressure")
            .candidate("hand", |x| pressure_axisym_hand(0.05, x))
            .states(frustum_states())
            .count(STATES)
            .run(),
    ));

    // shell element on a spherical arc, translations up to 0.2, rotations up to 0.3 rad
    let nodes: [ShellNode<f64>; 4] = std::array::from_fn(|i| {
        let phi = 0.2 + 0.1 * i as f64 / 3.0;
        ShellNode {
            r: 30.0 * phi.sin(),
            z: 30.0 * phi.cos(),
            theta: std::f64::consts::FRAC_PI_2 - phi,
            h: 1.0,
        }
    });
    let el = Shell4::new(nodes, 4, 3).unwrap();
    let hn = nodes.map(|n| ShellNodeHand {
        r: n.r,
        z: n.z,
        theta: n.theta,
        h: n.h,
    });
    let mat = LinearElastic::new(1e6, 0.3).unwrap();
    let xs = SVector::<f64, 12>::from_fn(|k, _| [hn[k / 3].r, hn[k / 3].z, 0.0][k % 3]);
    let amp = SVector::<f64, 12>::from_fn(|k, _| if k % 3 == 2 { 0.3 } else { 0.2 });
    reports.push((
        "shell K_I + K_G (L&P Eqs. 28-30)",
        Check::energy(|x| el.energy(&mat, &x))
            .name("shell element")
            .candidate("hand", |x| {
                let (_, f, ki, kg) = shell_kernel_hand(&hn, 1e6, 0.3, 5.0 / 6.0, 4, 3, &(x - xs));
                (f, ki + kg)
            })
            .states(States::perturb(xs, amp))
            .count(STATES)
            .run(),
    ));
    reports.push((
        "shell follower pressure (L&P Eq. 32)",
        Check::residual(|x| shell_load(-30.0, &x))
            .name("shell follower pressure")
            .candidate("hand", |x| shell_pressure_hand(&hn, -30.0, &(x - xs)))
            .states(States::perturb(xs, amp))
            .count(STATES)
            .run(),
    ));

    if !quiet {
        for (_, r) in &reports {
            println!("{r}");
        }
    }
    println!("largest relative difference over {STATES} random deformed states (f64)");
    println!(
        "{:<40} {:>11} {:>11} {:>11} {:>11} {:>11}",
        "kernel", "AD vs hand", "AD vs FD", "hand vs FD", "FD error", "K asymmetry"
    );
    for (label, r) in &reports {
        let hand = r.candidate("hand").unwrap();
        println!(
            "{:<40} {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e} {:>11.2e}",
            label,
            hand.tangent_vs_ad.max_rel,
            r.tangent_ad_vs_fd.max_rel,
            hand.tangent_vs_fd.max_rel,
            r.fd_error,
            r.ad_asymmetry.unwrap_or(f64::NAN),
        );
    }
    let failed: Vec<&str> = reports
        .iter()
        .filter(|(_, r)| !r.passed())
        .map(|(l, _)| *l)
        .collect();
    if failed.is_empty() {
        println!("all kernels: AD = hand (tol 1e-10) = FD (tol 1e-6)");
    } else {
        println!("FAILED: {failed:?}");
        std::process::exit(1);
    }
}
