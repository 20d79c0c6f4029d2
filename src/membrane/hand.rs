//! Hand-derived membrane kernels — **verification and benchmarks only**.
//!
//! Everything here is written out in closed form by hand: no num-dual, no automatic
//! differentiation. The kernels exist so that the AD kernels of the crate can be checked entry by
//! entry against an independent derivation, and so that their cost can be measured against a good
//! hand-written baseline (fixed-size nalgebra types, no heap allocation).
//!
//! Source: J. T. Oden and W. K. Kubitza, *Numerical analysis of nonlinear pneumatic structures*,
//! §4.1.1 (Eqs. 36–50, incompressible rubber membranes) and §5.2 (Eqs. 87–96, follower pressure).
//! The OCR of that report is badly garbled: the Mooney and neo-Hookean energies (Eqs. 42–43) and
//! the general form of the stresses (Eq. 40, S = 2 ∂W/∂C) are readable, but the explicit stress
//! formulas (Eqs. 46–47), the element stiffness relations (Eqs. 48 and 50) and most of the
//! pressure equations (Eqs. 87–90, 93–96) are not. Those expressions were derived here from the
//! readable definitions; each function says which parts are transcribed and which are derived.
//!
//! Conventions (shared with the AD kernels):
//! - flat triangle: dofs `x = (x0,y0,z0, x1,y1,z1, x2,y2,z2)`, `g[(n,a)] = ∂N_n/∂X_a` in 2-D local
//!   reference coordinates, F = Σ_n x_n ⊗ g_n (3×2), C = FᵀF (2×2), Π = A0·h0·W(C);
//! - displacement form: the element kernels take the reference positions X and the displacements
//!   u and share the elements' own kinematics ([`crate::membrane::tri3::kinematics`],
//!   [`crate::membrane::axisym2::strain`]): F = Q + H and C = I + 2E with E formed from u, never
//!   x = X + u (whose rounding costs u its low digits in f32 where |X| ≫ |u|); derivatives in u
//!   are derivatives in x;
//! - incompressible plane stress: C33 = 1/det C, I1 = tr C + 1/det C, I2 = det C + tr C/det C;
//! - Voigt order for in-plane tensors: (11, 22, 12), strain vector (E11, E22, 2E12);
//! - pressure loads are *external* loads (they enter the residual with a minus sign);
//! - axisymmetric dofs `(r0, z0, r1, z1)`.
use crate::scalar::Float;
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector3};

/// Material response in Voigt form: (W, s, D) with s = (S11, S22, S12) and
/// D = ∂s/∂(E11, E22, 2E12), at C = [[c11, c12], [c12, c22]].
type Voigt<F> = (F, [F; 3], [[F; 3]; 3]);

/// Mooney material response in Voigt form (see [`mooney_stress_hand`] for the derivation).
#[inline(always)]
fn mooney_voigt<F: Float>(c1: F, c2: F, c11: F, c22: F, c12: F) -> Voigt<F> {
    let two = F::of(2.0);
    let three = F::of(3.0);
    let four = F::of(4.0);
    let t = c11 + c22;
    let det = c11 * c22 - c12 * c12;
    let u = F::one() / det;
    let u2 = u * u;
    let a = c1 + c2 * t;
    let w = c1 * (t + u - three) + c2 * (det + t * u - three);
    // q = ∂det/∂(c11, c22, c12)
    let (q0, q1, q2) = (c22, c11, -two * c12);
    // ∂W/∂(c11,c22,c12) = (C1 + C2 u) e + (C2 − a u²) q,  e = (1, 1, 0)
    let k2 = c2 - a * u2;
    let ce = c1 + c2 * u;
    let g0 = ce + k2 * q0;
    let g1 = ce + k2 * q1;
    let g2 = k2 * q2;
    // ∂²W/∂(c11,c22,c12)² = 2 a u³ q qᵀ + (C2 − a u²) H_det − C2 u² (e qᵀ + q eᵀ)
    let k1 = two * a * u2 * u;
    let k3 = c2 * u2;
    let h00 = k1 * q0 * q0 - two * k3 * q0;
    let h11 = k1 * q1 * q1 - two * k3 * q1;
    let h22 = k1 * q2 * q2 - two * k2;
    let h01 = k1 * q0 * q1 + k2 - k3 * (q0 + q1);
    let h02 = (k1 * q0 - k3) * q2;
    let h12 = (k1 * q1 - k3) * q2;
    // D = M H M with M = diag(2, 2, 1) since (E11, E22, 2E12) = (c11/2, c22/2, c12) + const
    let d01 = four * h01;
    let d02 = two * h02;
    let d12 = two * h12;
    (
        w,
        [two * g0, two * g1, g2],
        [
            [four * h00, d01, d02],
            [d01, four * h11, d12],
            [d02, d12, h22],
        ],
    )
}

/// Neo-Hookean material response in Voigt form (Mooney with C2 = 0, simplified).
#[inline(always)]
fn neo_hookean_voigt<F: Float>(c: F, c11: F, c22: F, c12: F) -> Voigt<F> {
    let two = F::of(2.0);
    let four = F::of(4.0);
    let det = c11 * c22 - c12 * c12;
    let u = F::one() / det;
    let cu2 = c * u * u;
    let w = c * (c11 + c22 + u - F::of(3.0));
    let (q0, q1, q2) = (c22, c11, -two * c12);
    // ∂W/∂(c11,c22,c12) = C e − C u² q ;  ∂²W = 2 C u³ q qᵀ − C u² H_det
    let k1 = two * cu2 * u;
    let d02 = two * k1 * q0 * q2;
    let d12 = two * k1 * q1 * q2;
    let d01 = four * (k1 * q0 * q1 - cu2);
    (
        w,
        [two * (c - cu2 * q0), two * (c - cu2 * q1), -cu2 * q2],
        [
            [four * k1 * q0 * q0, d01, d02],
            [d01, four * k1 * q1 * q1, d12],
            [d02, d12, k1 * q2 * q2 + two * cu2],
        ],
    )
}

/// The triangle kernel shared by both materials: kinematics, f = s·Bᵀ, K = BᵀDB + geometric part.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // index loops mirror the B-matrix formulas
fn triangle_kernel<F: Float>(
    scale: F,
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<F, 9>,
    material: impl FnOnce(F, F, F) -> Voigt<F>,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>) {
    let (w, force, k, _) = triangle_kernel_parts(scale, g, x_ref, u, material, true);
    (w, force, k)
}

/// [`triangle_kernel`] with the geometric part returned apart: (Π, f, K, geo) where
/// geo[n][m] = scale·g_nᵀ S g_m (upper triangle, n ≤ m) and K includes it only if `with_geo`.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // index loops mirror the B-matrix formulas
fn triangle_kernel_parts<F: Float>(
    scale: F,
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<F, 9>,
    material: impl FnOnce(F, F, F) -> Voigt<F>,
    with_geo: bool,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>, [[F; 3]; 3]) {
    // the triangle's one kinematics (displacement form): F = Q + H, C = I + 2E from u
    let (fm, e) = crate::membrane::tri3::kinematics(g, x_ref, u);
    let f: [[F; 2]; 3] = std::array::from_fn(|i| [fm[(i, 0)], fm[(i, 1)]]);
    let (two, one) = (F::of(2.0), F::one());
    let (w, s, d) = material(one + two * e[0], one + two * e[1], two * e[2]);

    // B (3×9): δ(E11, E22, 2E12) = B δx, column 3n+i
    let mut b = [[F::zero(); 9]; 3];
    for n in 0..3 {
        let (gn0, gn1) = (g[(n, 0)], g[(n, 1)]);
        for i in 0..3 {
            let j = 3 * n + i;
            b[0][j] = f[i][0] * gn0;
            b[1][j] = f[i][1] * gn1;
            b[2][j] = f[i][0] * gn1 + f[i][1] * gn0;
        }
    }

    // internal force f = scale · Bᵀ s
    let mut force = SVector::<F, 9>::zeros();
    for j in 0..9 {
        force[j] = scale * (b[0][j] * s[0] + b[1][j] * s[1] + b[2][j] * s[2]);
    }

    // DB = scale · D B (3×9)
    let mut db = [[F::zero(); 9]; 3];
    for (k, dbk) in db.iter_mut().enumerate() {
        let (dk0, dk1, dk2) = (scale * d[k][0], scale * d[k][1], scale * d[k][2]);
        for j in 0..9 {
            dbk[j] = dk0 * b[0][j] + dk1 * b[1][j] + dk2 * b[2][j];
        }
    }

    // geometric (initial-stress) part: scale · (g_nᵀ S g_m) δ_ij
    let mut geo = [[F::zero(); 3]; 3];
    for n in 0..3 {
        let sg0 = s[0] * g[(n, 0)] + s[2] * g[(n, 1)];
        let sg1 = s[2] * g[(n, 0)] + s[1] * g[(n, 1)];
        for m in n..3 {
            geo[n][m] = scale * (sg0 * g[(m, 0)] + sg1 * g[(m, 1)]);
        }
    }

    // K = BᵀDB + geometric, upper triangle then mirror
    let mut k = SMatrix::<F, 9, 9>::zeros();
    for i in 0..9 {
        for j in i..9 {
            let mut v = b[0][i] * db[0][j] + b[1][i] * db[1][j] + b[2][i] * db[2][j];
            if with_geo && i % 3 == j % 3 {
                v += geo[i / 3][j / 3];
            }
            k[(i, j)] = v;
            k[(j, i)] = v;
        }
    }
    (scale * w, force, k, geo)
}

/// The geometric (initial-stress) stiffness K_G = A0 h0 [g_nᵀ S g_m] δ_ij as a 9×9 matrix from
/// the upper-triangle node blocks of [`triangle_kernel_parts`].
fn geometric_matrix<F: Float>(geo: &[[F; 3]; 3]) -> SMatrix<F, 9, 9> {
    let mut k = SMatrix::<F, 9, 9>::zeros();
    for n in 0..3 {
        for m in 0..3 {
            let v = geo[n.min(m)][n.max(m)];
            for i in 0..3 {
                k[(3 * n + i, 3 * m + i)] = v;
            }
        }
    }
    k
}

/// [`mooney_triangle_hand`] with its stiffness split into the material part K_M = A0 h0 BᵀDB
/// and the geometric part K_G = A0 h0 [g_nᵀ S g_m] δ_ij (K = K_M + K_G): returns
/// (Π, f, K_M, K_G). For verification of each part (the mutation tests drop or flip K_G).
pub fn mooney_triangle_parts_hand<F: Float>(
    c1: F,
    c2: F,
    h0: F,
    area0: F,
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<F, 9>,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>, SMatrix<F, 9, 9>) {
    let (w, f, k_m, geo) = triangle_kernel_parts(
        area0 * h0,
        g,
        x_ref,
        u,
        |c11, c22, c12| mooney_voigt(c1, c2, c11, c22, c12),
        false,
    );
    (w, f, k_m, geometric_matrix(&geo))
}

/// [`neo_hookean_triangle_hand`] split as in [`mooney_triangle_parts_hand`]: (Π, f, K_M, K_G).
pub fn neo_hookean_triangle_parts_hand<F: Float>(
    c: F,
    h0: F,
    area0: F,
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<F, 9>,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>, SMatrix<F, 9, 9>) {
    let (w, f, k_m, geo) = triangle_kernel_parts(
        area0 * h0,
        g,
        x_ref,
        u,
        |c11, c22, c12| neo_hookean_voigt(c, c11, c22, c12),
        false,
    );
    (w, f, k_m, geometric_matrix(&geo))
}

/// Second Piola–Kirchhoff stress S = 2 ∂W/∂C of an incompressible Mooney membrane in plane stress.
///
/// Transcribes Oden & Kubitza Eq. (40) (S = 2 ∂W/∂C once the hydrostatic pressure is eliminated
/// with σ33 = 0) for the Mooney energy Eq. (42), W = C1(I1 − 3) + C2(I2 − 3), with the
/// invariants of Eqs. (44)–(45). The explicit stress formulas Eqs. (46)–(47) are unreadable in the
/// OCR; the closed form below was derived by hand.
///
/// # Derivation
/// With t = tr C, J = det C (so C33 = 1/J): ∂t/∂C = I, ∂J/∂C = J C⁻¹, ∂(1/J)/∂C = −C⁻¹/J, hence
/// ∂I1/∂C = I − C⁻¹/J and ∂I2/∂C = J C⁻¹ + I/J − (t/J) C⁻¹, and
///
/// S = 2 [ (C1 + C2/J) I + (C2 J − (C1 + C2 t)/J) C⁻¹ ].
///
/// At C = I (J = 1, t = 2): S = 2[(C1 + C2) I + (C2 − C1 − 2C2) I] = 0, the unstressed state.
pub fn mooney_stress_hand<F: Float>(c1: F, c2: F, c: &Matrix2<F>) -> Matrix2<F> {
    let (_, s, _) = mooney_voigt(c1, c2, c[(0, 0)], c[(1, 1)], c[(0, 1)]);
    Matrix2::new(s[0], s[2], s[2], s[1])
}

/// Material tangent of the incompressible Mooney membrane in Voigt form:
/// D = ∂(S11, S22, S12)/∂(E11, E22, 2E12), E = (C − I)/2, i.e. D = 4 ∂²W/∂C∂C written as a 3×3.
///
/// This is the material operator of the stiffness relations Eq. (48) of Oden & Kubitza, which is
/// unreadable in the OCR; derived by hand.
///
/// # Derivation
/// Write W(c11, c22, c12) with t = c11 + c22, J = c11 c22 − c12², u = 1/J, a = C1 + C2 t and
/// q = ∂J/∂(c11, c22, c12) = (c22, c11, −2 c12), e = ∂t = (1, 1, 0). Then
/// W = C1(t + u − 3) + C2(J + t u − 3), ∂u = −u² q, ∂²u = 2u³ q qᵀ − u² H_J with
/// H_J = ∂²J = `[[0,1,0],[1,0,0],[0,0,−2]]`, so
///
/// ∂W = (C1 + C2 u) e + (C2 − a u²) q,
/// ∂²W = 2 a u³ q qᵀ + (C2 − a u²) H_J − C2 u² (e qᵀ + q eᵀ).
///
/// In tensor form this is d(C⁻¹) = −C⁻¹ dC C⁻¹, dJ = J C⁻¹ : dC applied to the stress of
/// [`mooney_stress_hand`]. Since (E11, E22, 2E12) = (c11/2, c22/2, c12) + const, the Voigt stress
/// is s = M ∂W and D = M ∂²W M with M = diag(2, 2, 1).
pub fn mooney_material_tangent_hand<F: Float>(c1: F, c2: F, c: &Matrix2<F>) -> Matrix3<F> {
    let (_, _, d) = mooney_voigt(c1, c2, c[(0, 0)], c[(1, 1)], c[(0, 1)]);
    Matrix3::new(
        d[0][0], d[0][1], d[0][2], d[1][0], d[1][1], d[1][2], d[2][0], d[2][1], d[2][2],
    )
}

/// Energy, internal force and tangent stiffness of a flat 3-node incompressible Mooney membrane
/// triangle: (Π, ∂Π/∂x, ∂²Π/∂x²) with Π = A0·h0·W(C).
///
/// This is the element relation Eq. (48) of Oden & Kubitza (Eq. 34 with the Mooney energy Eq. 42
/// and Eqs. 44–47 introduced). Eq. (48) is unreadable in the OCR; the force and stiffness below
/// were derived by hand.
///
/// # Derivation
/// F = Σ_n x_n ⊗ g_n, C = FᵀF, δC = δFᵀF + FᵀδF. With the Voigt strain ε = (E11, E22, 2E12),
/// δε = B δx where, for node n and direction i (column 3n+i),
/// B = (F_i1 g_n1, F_i2 g_n2, F_i1 g_n2 + F_i2 g_n1)ᵀ. Then
///
/// f = A0 h0 Bᵀ s (equivalently f_n = A0 h0 F S g_n),
/// K = A0 h0 (Bᵀ D B + [g_nᵀ S g_m] δ_ij),
///
/// the second term being the geometric (initial-stress) stiffness from δ²C = 2 δFᵀδF; s and D
/// are from [`mooney_stress_hand`] and [`mooney_material_tangent_hand`].
pub fn mooney_triangle_hand<F: Float>(
    c1: F,
    c2: F,
    h0: F,
    area0: F,
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<F, 9>,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>) {
    triangle_kernel(area0 * h0, g, x_ref, u, |c11, c22, c12| {
        mooney_voigt(c1, c2, c11, c22, c12)
    })
}

/// Energy, internal force and tangent stiffness of a flat 3-node incompressible neo-Hookean
/// membrane triangle, W = C(I1 − 3) (Oden & Kubitza Eq. 43).
///
/// This is the element relation Eq. (50) of the paper, unreadable in the OCR; derived by hand as
/// the C2 = 0 case of [`mooney_triangle_hand`], simplified.
///
/// # Derivation
/// With J = det C, u = 1/J, q = (c22, c11, −2c12): ∂W/∂(c11, c22, c12) = C (e − u² q),
/// ∂²W = C (2u³ q qᵀ − u² H_J), i.e. S = 2C (I − C⁻¹/J); the element assembly is the one
/// described for [`mooney_triangle_hand`].
pub fn neo_hookean_triangle_hand<F: Float>(
    c: F,
    h0: F,
    area0: F,
    g: &SMatrix<F, 3, 2>,
    x_ref: &SVector<F, 9>,
    u: &SVector<F, 9>,
) -> (F, SVector<F, 9>, SMatrix<F, 9, 9>) {
    triangle_kernel(area0 * h0, g, x_ref, u, |c11, c22, c12| {
        neo_hookean_voigt(c, c11, c22, c12)
    })
}

/// Skew matrix [v]× with [v]× w = v × w.
#[inline(always)]
fn skew<F: Float>(v: &Vector3<F>) -> Matrix3<F> {
    let z = F::zero();
    Matrix3::new(z, -v[2], v[1], v[2], z, -v[0], -v[1], v[0], z)
}

/// External follower-pressure load of a flat triangle and its load stiffness L = ∂Q/∂x.
///
/// Transcribes Oden & Kubitza §5.2: the total force on the deformed element is p·A·n (Eq. 89),
/// with the normal from the cross product of two edges from a common node (Eqs. 91–92, readable:
/// z_N = y_N − y_3, n ∝ ε_ijk z_1j z_2k), split equally over the three nodes (Eqs. 93–95), so every
/// node gets Q = (p/6)(x1 − x0) × (x2 − x0). Eqs. (87)–(90) and (93)–(96) are unreadable in the
/// OCR; the linearization below was derived by hand (the paper does not give one).
///
/// # Derivation
/// With a = x1 − x0, b = x2 − x0: δQ = (p/6)(δa × b + a × δb) = (p/6)(`[a]×` δb − `[b]×` δa), so
/// ∂Q/∂x0 = (p/6)[x2 − x1]×, ∂Q/∂x1 = (p/6)[x0 − x2]×, ∂Q/∂x2 = (p/6)[x1 − x0]×
/// (cyclic: ∂Q/∂x_k = (p/6)[x_{k+2} − x_{k+1}]×). Every node row block is the same 3×9 strip.
pub fn pressure_triangle_hand<F: Float>(
    p: F,
    x: &SVector<F, 9>,
) -> (SVector<F, 9>, SMatrix<F, 9, 9>) {
    let x0 = Vector3::new(x[0], x[1], x[2]);
    let x1 = Vector3::new(x[3], x[4], x[5]);
    let x2 = Vector3::new(x[6], x[7], x[8]);
    let k = p / F::of(6.0);
    let a = x1 - x0;
    let b = x2 - x0;
    let q = a.cross(&b) * k;
    let blocks = [
        skew(&((x2 - x1) * k)),
        skew(&((x0 - x2) * k)),
        skew(&(a * k)),
    ];
    let mut load = SVector::<F, 9>::zeros();
    let mut l = SMatrix::<F, 9, 9>::zeros();
    for n in 0..3 {
        for i in 0..3 {
            load[3 * n + i] = q[i];
            for (m, blk) in blocks.iter().enumerate() {
                for j in 0..3 {
                    l[(3 * n + i, 3 * m + j)] = blk[(i, j)];
                }
            }
        }
    }
    (load, l)
}

/// External follower-pressure load of an axisymmetric 2-node membrane (conical frustum) and its
/// 4×4 load stiffness, dofs (r0, z0, r1, z1).
///
/// The axisymmetric counterpart of Oden & Kubitza §5.2 (Eqs. 87–96), which treat flat triangles
/// only; derived by hand. Pressure p acts towards n ds = (−dz, dr).
///
/// # Derivation
/// r(ξ) = (1−ξ) r0 + ξ r1, z likewise, Δr = r1 − r0, Δz = z1 − z0 (the derivatives r', z').
/// Q_a = 2πp (−Δz, Δr) ∫₀¹ N_a r dξ, and ∫(1−ξ) r = (2r0 + r1)/6, ∫ξ r = (r0 + 2r1)/6, so with
/// κ = πp/3, s0 = 2r0 + r1, s1 = r0 + 2r1:
///
/// Q = κ (−s0 Δz, s0 Δr, −s1 Δz, s1 Δr).
///
/// Differentiating with ∂s0 = (2,0,1,0), ∂s1 = (1,0,2,0), ∂Δr = (−1,0,1,0), ∂Δz = (0,−1,0,1):
/// rows κ(−2Δz, s0, −Δz, −s0), κ(2Δr − s0, 0, Δr + s0, 0), κ(−Δz, s1, −2Δz, −s1),
/// κ(Δr − s1, 0, 2Δr + s1, 0).
pub fn pressure_axisym_hand<F: Float>(
    p: F,
    x: &SVector<F, 4>,
) -> (SVector<F, 4>, SMatrix<F, 4, 4>) {
    let two = F::of(2.0);
    let kappa = F::PI() * p / F::of(3.0);
    let (r0, z0, r1, z1) = (x[0], x[1], x[2], x[3]);
    let dr = r1 - r0;
    let dz = z1 - z0;
    let s0 = two * r0 + r1;
    let s1 = r0 + two * r1;
    let load = SVector::<F, 4>::new(-s0 * dz, s0 * dr, -s1 * dz, s1 * dr) * kappa;
    let z = F::zero();
    #[rustfmt::skip]
    let l = SMatrix::<F, 4, 4>::new(
        -two * dz,     s0, -dz,           -s0,
        two * dr - s0, z,  dr + s0,       z,
        -dz,           s1, -two * dz,     -s1,
        dr - s1,       z,  two * dr + s1, z,
    ) * kappa;
    (load, l)
}

/// Energy, internal force and stiffness of an axisymmetric 2-node incompressible Mooney membrane
/// (conical frustum), dofs (r0, z0, r1, z1), reference nodes `x_ref = (R0, Z0, R1, Z1)`, at the
/// displacements u (a = λs², b = λθ² formed from u by the frustum's kinematics
/// [`crate::membrane::axisym2::strain`], a = 1 + 2E_ss, b = 1 + 2E_θθ).
///
/// Uses the Mooney energy of Oden & Kubitza Eq. (42) with the incompressible invariants
/// Eqs. (44)–(45) for C = diag(λs², λθ²); the axisymmetric element is not in the paper and was
/// derived by hand. Π = 2π h0 Σ_gp w_gp R(ξ_gp) L0 W(C), two-point Gauss rule
/// (ξ = ½ ∓ 1/(2√3), w = ½). R may vanish at one node (a pole): the Gauss points are interior.
///
/// # Derivation
/// With a = λs² = (Δr² + Δz²)/L0² and b = λθ² = r(ξ)²/R(ξ)²:
/// W(a, b) = C1(a + b + 1/(ab) − 3) + C2(ab + 1/a + 1/b − 3),
/// W_a = C1(1 − 1/(a²b)) + C2(b − 1/a²), W_b = C1(1 − 1/(ab²)) + C2(a − 1/b²),
/// W_aa = 2(C1/b + C2)/a³, W_bb = 2(C1/a + C2)/b³, W_ab = C1/(a²b²) + C2.
/// Kinematics: ∂a = (2/L0²)(−Δr, −Δz, Δr, Δz), ∂²a = (2/L0²) [[I, −I], [−I, I]];
/// ∂b = (2r/R²) ν, ∂²b = (2/R²) ν νᵀ with ν = (1−ξ, 0, ξ, 0). Then per Gauss point
/// f += c (W_a ∂a + W_b ∂b) and
/// K += c (W_aa ∂a∂aᵀ + W_ab (∂a∂bᵀ + ∂b∂aᵀ) + W_bb ∂b∂bᵀ + W_a ∂²a + W_b ∂²b),
/// c = 2π h0 w R L0.
pub fn mooney_axisym_hand<F: Float>(
    c1: F,
    c2: F,
    h0: F,
    x_ref: &SVector<F, 4>,
    u: &SVector<F, 4>,
) -> (F, SVector<F, 4>, SMatrix<F, 4, 4>) {
    let one = F::one();
    let two = F::of(2.0);
    let three = F::of(3.0);
    let half = F::of(0.5);
    let (dr_ref, dz_ref) = (x_ref[2] - x_ref[0], x_ref[3] - x_ref[1]);
    let l0sq = dr_ref * dr_ref + dz_ref * dz_ref;
    let l0 = num_traits::Float::sqrt(l0sq);
    // current Δr, Δz from the displacements (ΔX + Δu, never x = X + u)
    let (dr, dz) = (dr_ref + (u[2] - u[0]), dz_ref + (u[3] - u[1]));
    // the frustum's one kinematics: a = 1 + 2E_ss, b = 1 + 2E_θθ from u
    let strain = |xi: F| crate::membrane::axisym2::strain(x_ref, u, xi);
    // meridional stretch squared, constant over the element
    let a = one + two * strain(F::zero())[0];
    let ia = one / a;
    let ia2 = ia * ia;
    let two_l0 = two / l0sq;
    let da = [-dr * two_l0, -dz * two_l0, dr * two_l0, dz * two_l0];

    let mut energy = F::zero();
    let mut force = SVector::<F, 4>::zeros();
    let mut k = SMatrix::<F, 4, 4>::zeros();
    // accumulated coefficient of ∂²a (the same pattern at both Gauss points)
    let mut coef_aa = F::zero();
    // the frustum's 2-point rule on [0, 1] (weights ½, used as `half` below)
    for (xi, _) in crate::quadrature::unit_rule::<F, 2>() {
        let n0 = one - xi;
        let rr = n0 * x_ref[0] + xi * x_ref[2];
        let ir2 = one / (rr * rr);
        let b = one + two * strain(xi)[1];
        // r/R = λθ = √b
        let r = num_traits::Float::sqrt(b) * rr;
        let ib = one / b;
        let ib2 = ib * ib;
        let iab = ia * ib;
        let w = c1 * (a + b + iab - three) + c2 * (a * b + ia + ib - three);
        let wa = c1 * (one - ia * iab) + c2 * (b - ia2);
        let wb = c1 * (one - ib * iab) + c2 * (a - ib2);
        let waa = two * (c1 * ib + c2) * ia2 * ia;
        let wbb = two * (c1 * ia + c2) * ib2 * ib;
        let wab = c1 * iab * iab + c2;
        let c = two * F::PI() * h0 * half * rr * l0;
        energy += c * w;
        // ∂b = β ν with ν = (n0, 0, xi, 0)
        let beta = two * r * ir2;
        let nu = [n0, F::zero(), xi, F::zero()];
        let db = [beta * n0, F::zero(), beta * xi, F::zero()];
        let cwb2 = c * wb * two * ir2;
        for i in 0..4 {
            force[i] += c * (wa * da[i] + wb * db[i]);
            for j in i..4 {
                let v = waa * da[i] * da[j]
                    + wab * (da[i] * db[j] + db[i] * da[j])
                    + wbb * db[i] * db[j];
                k[(i, j)] += c * v + cwb2 * nu[i] * nu[j];
            }
        }
        coef_aa += c * wa * two_l0;
    }
    // ∂²a = (2/L0²)[[I, −I], [−I, I]]
    for i in 0..2 {
        k[(i, i)] += coef_aa;
        k[(i + 2, i + 2)] += coef_aa;
        k[(i, i + 2)] -= coef_aa;
    }
    for i in 0..4 {
        for j in 0..i {
            k[(i, j)] = k[(j, i)];
        }
    }
    (energy, force, k)
}

/// The geometric (initial-stress) part of [`mooney_axisym_hand`]'s stiffness alone:
/// K_G = Σ_gp c (W_a ∂²a + W_b ∂²b), with ∂²a = (2/L0²)[[I, −I], [−I, I]] and
/// ∂²b = (2/R²) ν νᵀ (see the derivation there); K − K_G is the material part. For verification
/// (the mutation tests drop it).
pub fn mooney_axisym_geometric_hand<F: Float>(
    c1: F,
    c2: F,
    h0: F,
    x_ref: &SVector<F, 4>,
    u: &SVector<F, 4>,
) -> SMatrix<F, 4, 4> {
    let one = F::one();
    let two = F::of(2.0);
    let half = F::of(0.5);
    let (dr_ref, dz_ref) = (x_ref[2] - x_ref[0], x_ref[3] - x_ref[1]);
    let l0sq = dr_ref * dr_ref + dz_ref * dz_ref;
    let l0 = num_traits::Float::sqrt(l0sq);
    let strain = |xi: F| crate::membrane::axisym2::strain(x_ref, u, xi);
    let a = one + two * strain(F::zero())[0];
    let ia = one / a;
    let mut k = SMatrix::<F, 4, 4>::zeros();
    let mut coef_aa = F::zero();
    // the frustum's 2-point rule on [0, 1] (weights ½, used as `half` below)
    for (xi, _) in crate::quadrature::unit_rule::<F, 2>() {
        let n0 = one - xi;
        let rr = n0 * x_ref[0] + xi * x_ref[2];
        let ir2 = one / (rr * rr);
        let b = one + two * strain(xi)[1];
        let ib = one / b;
        let iab = ia * ib;
        let wa = c1 * (one - ia * iab) + c2 * (b - ia * ia);
        let wb = c1 * (one - ib * iab) + c2 * (a - ib * ib);
        let c = two * F::PI() * h0 * half * rr * l0;
        let nu = [n0, F::zero(), xi, F::zero()];
        let cwb2 = c * wb * two * ir2;
        for i in 0..4 {
            for j in 0..4 {
                k[(i, j)] += cwb2 * nu[i] * nu[j];
            }
        }
        coef_aa += c * wa * two / l0sq;
    }
    for i in 0..2 {
        k[(i, i)] += coef_aa;
        k[(i + 2, i + 2)] += coef_aa;
        k[(i, i + 2)] -= coef_aa;
        k[(i + 2, i)] -= coef_aa;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{MembraneEnergy, Mooney, NeoHookean};

    /// The crate's one seeded generator (`verify::rng`, PCG64) wrapped for these tests.
    struct TestRng(crate::verify::Rng);
    impl TestRng {
        fn new(seed: u64) -> Self {
            Self(crate::verify::rng(seed))
        }
        fn unit(&mut self) -> f64 {
            rand::Rng::random::<f64>(&mut self.0)
        }
        /// uniform in [lo, hi)
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
    }

    /// Random reference triangle in 2-D: (g, A0) and its nodes.
    fn reference_triangle(rng: &mut TestRng) -> (SMatrix<f64, 3, 2>, f64, [[f64; 2]; 3]) {
        let xr = [
            [rng.range(-0.1, 0.1), rng.range(-0.1, 0.1)],
            [1.0 + rng.range(-0.2, 0.2), rng.range(-0.2, 0.2)],
            [rng.range(-0.2, 0.5), 0.9 + rng.range(-0.2, 0.2)],
        ];
        let (j00, j10) = (xr[1][0] - xr[0][0], xr[1][1] - xr[0][1]);
        let (j01, j11) = (xr[2][0] - xr[0][0], xr[2][1] - xr[0][1]);
        let det = j00 * j11 - j01 * j10;
        // rows of J⁻¹ are ∇N1, ∇N2
        let g1 = [j11 / det, -j01 / det];
        let g2 = [-j10 / det, j00 / det];
        let g =
            SMatrix::<f64, 3, 2>::new(-g1[0] - g2[0], -g1[1] - g2[1], g1[0], g1[1], g2[0], g2[1]);
        (g, 0.5 * det, xr)
    }

    /// The reference positions of [`reference_triangle`]'s nodes in 3-D (z = 0).
    fn flat_reference(xr: &[[f64; 2]; 3]) -> SVector<f64, 9> {
        SVector::from_fn(|j, _| if j % 3 == 2 { 0.0 } else { xr[j / 3][j % 3] })
    }

    /// Rotation matrix from an axis-angle vector (Rodrigues).
    fn rotation(w: [f64; 3]) -> Matrix3<f64> {
        let v = Vector3::new(w[0], w[1], w[2]);
        let th = v.norm();
        let k = skew(&(v / th));
        Matrix3::identity() + k * th.sin() + k * k * (1.0 - th.cos())
    }

    /// Deformed state: stretched, rotated, translated and perturbed reference triangle.
    fn deformed_triangle(rng: &mut TestRng, xr: &[[f64; 2]; 3], noise: f64) -> SVector<f64, 9> {
        let rot = rotation([
            rng.range(-2.0, 2.0),
            rng.range(-2.0, 2.0),
            rng.range(0.1, 2.0),
        ]);
        let (l1, l2) = (rng.range(0.8, 1.8), rng.range(0.8, 1.8));
        let shift = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        let mut x = SVector::<f64, 9>::zeros();
        for n in 0..3 {
            let p = rot * Vector3::new(l1 * xr[n][0], l2 * xr[n][1], 0.0) + shift;
            for i in 0..3 {
                x[3 * n + i] = p[i] + rng.range(-noise, noise);
            }
        }
        x
    }

    fn max_abs<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
        m.iter().fold(0.0f64, |a, v| a.max(v.abs()))
    }

    fn assert_close<const R: usize, const C: usize>(
        a: &SMatrix<f64, R, C>,
        b: &SMatrix<f64, R, C>,
        rel: f64,
        what: &str,
    ) {
        let scale = max_abs(b).max(1e-300);
        let err = max_abs(&(a - b));
        assert!(
            err <= rel * scale,
            "{what}: max err {err:e} vs scale {scale:e}"
        );
    }

    #[test]
    fn hand_stress_zero_at_identity_and_matches_energy() {
        let mut rng = TestRng::new(7);
        for _ in 0..10 {
            let (c1, c2) = (rng.range(0.5, 10.0), rng.range(0.0, 3.0));
            let s = mooney_stress_hand(c1, c2, &Matrix2::identity());
            assert!(max_abs(&s) < 1e-14 * (c1 + c2), "S(I) = {s}");
            let d = mooney_material_tangent_hand(c1, c2, &Matrix2::identity());
            // small-strain limit: incompressible plane stress with μ = 2(C1 + C2), E = 3μ, ν = ½:
            // D = [[E/(1−ν²), νE/(1−ν²), 0], [νE/(1−ν²), E/(1−ν²), 0], [0, 0, μ]] = μ[[4,2,0],[2,4,0],[0,0,1]]
            let mu = 2.0 * (c1 + c2);
            let d_lin = Matrix3::new(4.0, 2.0, 0.0, 2.0, 4.0, 0.0, 0.0, 0.0, 1.0) * mu;
            assert_close(&d, &d_lin, 1e-14, "linearized D");

            // random C (SPD): S = 2∂W/∂C and D = ∂s/∂(E11,E22,2E12) against FD of the material crate
            let (a11, a22, a12) = (
                rng.range(0.5, 2.5),
                rng.range(0.5, 2.5),
                rng.range(-0.4, 0.4),
            );
            let mat = Mooney::new(c1, c2).unwrap();
            let cm = |e: &SVector<f64, 3>| Matrix2::new(2.0 * e[0], e[2], e[2], 2.0 * e[1]);
            // W as a function of the Voigt strain e = (E11, E22, 2E12) = (c11/2, c22/2, c12) + const:
            // S = ∂W/∂e and D = ∂²W/∂e² against AD and FD, by the harness
            let e = SVector::<f64, 3>::new(a11 / 2.0, a22 / 2.0, a12);
            let report = crate::verify::Check::energy(|e| {
                mat.energy(&Matrix2::new(e[0] * 2.0, e[2], e[2], e[1] * 2.0))
            })
            .name("hand Mooney S and D")
            .hand(
                |e| {
                    let s = mooney_stress_hand(c1, c2, &cm(e));
                    SVector::<f64, 3>::new(s[(0, 0)], s[(1, 1)], s[(0, 1)])
                },
                |e| mooney_material_tangent_hand(c1, c2, &cm(e)),
            )
            .states(crate::verify::States::List(vec![e]))
            .tolerances(1e-10, 1e-7)
            .run();
            assert!(report.passed(), "{report}");
        }
    }

    #[test]
    fn hand_triangle_fd_mooney_and_neo_hookean() {
        let mut rng = TestRng::new(12345);
        for case in 0..8 {
            let (g, a0, xr) = reference_triangle(&mut rng);
            let x0 = flat_reference(&xr);
            let x = deformed_triangle(&mut rng, &xr, 0.1);
            let (c1, c2, h0) = (
                rng.range(0.5, 10.0),
                rng.range(0.0, 3.0),
                rng.range(0.01, 0.2),
            );

            let (e, _, k) = mooney_triangle_hand(c1, c2, h0, a0, &g, &x0, &(x - x0));
            // energy agrees with the material crate's W
            let fm = {
                let fd = crate::membrane::tri3::gradient(&g, &x);
                let dot = |a: usize, b: usize| fd.column(a).dot(&fd.column(b));
                Matrix2::new(dot(0, 0), dot(0, 1), dot(1, 0), dot(1, 1))
            };
            let ew = a0 * h0 * Mooney::new(c1, c2).unwrap().energy::<f64>(&fm);
            assert!(
                (e - ew).abs() <= 1e-12 * ew.abs().max(1.0),
                "case {case}: energy {e} vs {ew}"
            );
            // force and stiffness against the AD Hessian of Π = A₀h₀W(C) (Tri3 on the same
            // reference triangle) and central differences, by the harness
            let tri =
                crate::membrane::Tri3::new(xr.map(|p| Vector3::new(p[0], p[1], 0.0)), h0).unwrap();
            assert!((tri.area - a0).abs() < 1e-14 * a0);
            let states = || crate::verify::States::List(vec![x]);
            let mooney = Mooney::new(c1, c2).unwrap();
            let report = crate::verify::Check::energy(|y| {
                tri.energy(&mooney, &x0, &crate::verify::displacement(&y, &x0))
            })
            .name("hand Mooney triangle")
            .candidate("hand", |y| {
                let (_, f, k) = mooney_triangle_hand(c1, c2, h0, a0, &g, &x0, &(y - x0));
                (f, k)
            })
            .candidate_energy("hand", |y| {
                mooney_triangle_hand(c1, c2, h0, a0, &g, &x0, &(y - x0)).0
            })
            .states(states())
            .run();
            assert!(report.passed(), "case {case}:\n{report}");
            let neo = NeoHookean::new(c1).unwrap();
            let report = crate::verify::Check::energy(|y| {
                tri.energy(&neo, &x0, &crate::verify::displacement(&y, &x0))
            })
            .name("hand neo-Hookean triangle")
            .candidate("hand", |y| {
                let (_, f, k) = neo_hookean_triangle_hand(c1, h0, a0, &g, &x0, &(y - x0));
                (f, k)
            })
            .states(states())
            .run();
            assert!(report.passed(), "case {case}:\n{report}");
            assert_close(&k, &k.transpose(), 1e-14, "mooney K symmetric");

            let (e, f, k) = neo_hookean_triangle_hand(c1, h0, a0, &g, &x0, &(x - x0));
            let ew = a0 * h0 * NeoHookean::new(c1).unwrap().energy::<f64>(&fm);
            assert!(
                (e - ew).abs() <= 1e-12 * ew.abs().max(1.0),
                "case {case}: nh energy {e} vs {ew}"
            );
            let (em, fmo, km) = mooney_triangle_hand(c1, 0.0, h0, a0, &g, &x0, &(x - x0));
            assert!((e - em).abs() <= 1e-13 * em.abs());
            assert_close(&f, &fmo, 1e-13, "neo-Hookean = Mooney(C2=0) force");
            assert_close(&k, &km, 1e-13, "neo-Hookean = Mooney(C2=0) stiffness");
        }
    }

    #[test]
    fn hand_triangle_rigid_motion_is_stress_free() {
        let mut rng = TestRng::new(99);
        for _ in 0..5 {
            let (g, a0, xr) = reference_triangle(&mut rng);
            let x0 = flat_reference(&xr);
            let rot = rotation([
                rng.range(-2.0, 2.0),
                rng.range(-2.0, 2.0),
                rng.range(0.1, 2.0),
            ]);
            let mut x = SVector::<f64, 9>::zeros();
            for n in 0..3 {
                let p = rot * Vector3::new(xr[n][0], xr[n][1], 0.0) + Vector3::new(0.3, -0.2, 1.1);
                x.fixed_rows_mut::<3>(3 * n).copy_from(&p);
            }
            let (e, f, k) = mooney_triangle_hand(2.0, 0.5, 0.1, a0, &g, &x0, &(x - x0));
            assert!(e.abs() < 1e-13 && max_abs(&f) < 1e-13, "e {e}, f {f}");
            // rigid translations are in the kernel of K
            let t = SVector::<f64, 9>::from_fn(|j, _| if j % 3 == 0 { 1.0 } else { 0.0 });
            assert!(max_abs(&(k * t)) < 1e-12 * max_abs(&k));
        }
    }

    #[test]
    fn hand_pressure_triangle() {
        let mut rng = TestRng::new(2024);
        for _ in 0..8 {
            let (_, _, xr) = reference_triangle(&mut rng);
            let x = deformed_triangle(&mut rng, &xr, 0.2);
            let p = rng.range(-3.0, 3.0);
            let (q, _) = pressure_triangle_hand(p, &x);
            let report =
                crate::verify::Check::residual(|y| crate::membrane::pressure::triangle_load(p, &y))
                    .name("hand triangle pressure")
                    .candidate("hand", |y| pressure_triangle_hand(p, y))
                    .states(crate::verify::States::List(vec![x]))
                    .tolerances(1e-10, 1e-7)
                    .run();
            assert!(report.passed(), "{report}");

            // total load = p A n with A from Heron's formula and n ⟂ both edges
            let node = |n: usize| Vector3::new(x[3 * n], x[3 * n + 1], x[3 * n + 2]);
            let (a, b, c) = (
                (node(1) - node(0)).norm(),
                (node(2) - node(1)).norm(),
                (node(0) - node(2)).norm(),
            );
            let s = 0.5 * (a + b + c);
            let area = (s * (s - a) * (s - b) * (s - c)).sqrt();
            let total = Vector3::new(q[0] + q[3] + q[6], q[1] + q[4] + q[7], q[2] + q[5] + q[8]);
            assert!((total.norm() - p.abs() * area).abs() < 1e-12 * area * p.abs().max(1.0));
            let e1 = node(1) - node(0);
            let e2 = node(2) - node(0);
            assert!(total.dot(&e1).abs() < 1e-12 && total.dot(&e2).abs() < 1e-12);
            // direction: along (x1−x0)×(x2−x0) for p > 0
            assert!(total.dot(&e1.cross(&e2)) * p > 0.0);
            // every node gets the same third
            for n in 1..3 {
                for i in 0..3 {
                    assert_eq!(q[3 * n + i], q[i]);
                }
            }
        }
    }

    #[test]
    fn hand_pressure_axisym() {
        let mut rng = TestRng::new(31);
        for _ in 0..8 {
            let x = SVector::<f64, 4>::new(
                rng.range(0.0, 2.0),
                rng.range(-1.0, 1.0),
                rng.range(0.0, 2.0),
                rng.range(-1.0, 1.0),
            );
            let p = rng.range(-3.0, 3.0);
            let (q, _) = pressure_axisym_hand(p, &x);
            let report =
                crate::verify::Check::residual(|y| crate::membrane::pressure::axisym_load(p, &y))
                    .name("hand frustum pressure")
                    .candidate("hand", |y| pressure_axisym_hand(p, y))
                    .states(crate::verify::States::List(vec![x]))
                    .tolerances(1e-10, 1e-7)
                    .run();
            assert!(report.passed(), "{report}");
            // independent check by 3-point Gauss quadrature (exact for quadratics)
            let mut qq = SVector::<f64, 4>::zeros();
            let (dr, dz) = (x[2] - x[0], x[3] - x[1]);
            for (xi, w) in crate::quadrature::unit_rule::<f64, 3>() {
                let r = (1.0 - xi) * x[0] + xi * x[2];
                for (a, na) in [(0, 1.0 - xi), (1, xi)] {
                    qq[2 * a] += 2.0 * std::f64::consts::PI * p * w * na * r * (-dz);
                    qq[2 * a + 1] += 2.0 * std::f64::consts::PI * p * w * na * r * dr;
                }
            }
            assert_close(&q, &qq, 1e-13, "axisym pressure load");
        }
        // flat annulus at constant z: total vertical force p π (r1² − r0²), upward for p > 0
        let (q, _) = pressure_axisym_hand(2.0, &SVector::<f64, 4>::new(1.0, 0.5, 3.0, 0.5));
        assert!((q[1] + q[3] - 2.0 * std::f64::consts::PI * 8.0).abs() < 1e-12);
        assert!(q[0].abs() < 1e-15 && q[2].abs() < 1e-15);
    }

    fn random_axisym(rng: &mut TestRng, pole: bool) -> (SVector<f64, 4>, SVector<f64, 4>) {
        let r0 = if pole { 0.0 } else { rng.range(0.3, 2.0) };
        let xr = SVector::<f64, 4>::new(
            r0,
            rng.range(-1.0, 1.0),
            rng.range(0.3, 2.0) + 0.5,
            rng.range(-1.0, 1.0),
        );
        let lam = rng.range(0.8, 1.6);
        let r0c = if pole {
            0.0
        } else {
            lam * xr[0] + rng.range(-0.1, 0.1)
        };
        let x = SVector::<f64, 4>::new(
            r0c,
            lam * xr[1] + rng.range(-0.2, 0.2),
            lam * xr[2] + rng.range(-0.1, 0.1),
            lam * xr[3] + rng.range(-0.2, 0.2),
        );
        (xr, x)
    }

    #[test]
    fn hand_axisym_mooney_fd() {
        let mut rng = TestRng::new(4711);
        for case in 0..10 {
            let (xr, x) = random_axisym(&mut rng, case % 3 == 0);
            let (c1, c2, h0) = (
                rng.range(0.5, 10.0),
                rng.range(0.0, 3.0),
                rng.range(0.01, 0.2),
            );
            let (e, _, k) = mooney_axisym_hand(c1, c2, h0, &xr, &(x - xr));
            // against the AD Hessian of the frustum's energy (Axisym2, same reference) and FD
            let el = crate::membrane::Axisym2::new(xr, h0).unwrap();
            let m = Mooney::new(c1, c2).unwrap();
            let report = crate::verify::Check::energy(|y| {
                el.energy(&m, &crate::verify::displacement(&y, &xr))
            })
            .name("hand frustum")
            .candidate("hand", |y| {
                let (_, f, k) = mooney_axisym_hand(c1, c2, h0, &xr, &(y - xr));
                (f, k)
            })
            .states(crate::verify::States::List(vec![x]))
            .run();
            assert!(report.passed(), "case {case}:\n{report}");
            assert_close(&k, &k.transpose(), 1e-15, "axisym K symmetric");

            // energy against the material crate with C = diag(λs², λθ²)
            let l0 = ((xr[2] - xr[0]).powi(2) + (xr[3] - xr[1]).powi(2)).sqrt();
            let ls2 = ((x[2] - x[0]).powi(2) + (x[3] - x[1]).powi(2)) / (l0 * l0);
            let mut ew = 0.0;
            for (xi, _) in crate::quadrature::unit_rule::<f64, 2>() {
                let rr = (1.0 - xi) * xr[0] + xi * xr[2];
                let r = (1.0 - xi) * x[0] + xi * x[2];
                let c = Matrix2::new(ls2, 0.0, 0.0, (r / rr).powi(2));
                ew += 2.0
                    * std::f64::consts::PI
                    * h0
                    * 0.5
                    * rr
                    * l0
                    * Mooney::new(c1, c2).unwrap().energy::<f64>(&c);
            }
            assert!(
                (e - ew).abs() < 1e-12 * ew.abs().max(1.0),
                "axisym energy {e} vs {ew}"
            );
        }
        // undeformed and rigidly translated in z: no energy, no force
        let (xr, _) = random_axisym(&mut rng, false);
        let x = xr + SVector::<f64, 4>::new(0.0, 0.7, 0.0, 0.7);
        let (e, f, _) = mooney_axisym_hand(2.0, 0.3, 0.1, &xr, &(x - xr));
        assert!(e.abs() < 1e-13 && max_abs(&f) < 1e-13);
    }

    fn cast<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> SMatrix<f32, R, C> {
        m.map(|v| v as f32)
    }
    fn back<const R: usize, const C: usize>(m: &SMatrix<f32, R, C>) -> SMatrix<f64, R, C> {
        m.map(|v| v as f64)
    }

    #[test]
    fn hand_f32_agrees_with_f64() {
        let mut rng = TestRng::new(5);
        for _ in 0..5 {
            let (g, a0, xr) = reference_triangle(&mut rng);
            let x0 = flat_reference(&xr);
            let x = deformed_triangle(&mut rng, &xr, 0.1);
            let (e, f, k) = mooney_triangle_hand(3.0, 0.5, 0.1, a0, &g, &x0, &(x - x0));
            let (e32, f32_, k32) = mooney_triangle_hand(
                3.0f32,
                0.5,
                0.1,
                a0 as f32,
                &cast(&g),
                &cast(&x0),
                &cast(&(x - x0)),
            );
            assert!((e32 as f64 - e).abs() < 1e-4 * e.abs().max(1e-3));
            assert_close(&back(&f32_), &f, 1e-3, "f32 force");
            assert_close(&back(&k32), &k, 1e-3, "f32 stiffness");
            let (_, f32_, k32) = neo_hookean_triangle_hand(
                3.0f32,
                0.1,
                a0 as f32,
                &cast(&g),
                &cast(&x0),
                &cast(&(x - x0)),
            );
            let (_, f, k) = neo_hookean_triangle_hand(3.0, 0.1, a0, &g, &x0, &(x - x0));
            assert_close(&back(&f32_), &f, 1e-3, "f32 nh force");
            assert_close(&back(&k32), &k, 1e-3, "f32 nh stiffness");
            let (q32, l32) = pressure_triangle_hand(1.5f32, &cast(&x));
            let (q, l) = pressure_triangle_hand(1.5, &x);
            assert_close(&back(&q32), &q, 1e-5, "f32 pressure");
            assert_close(&back(&l32), &l, 1e-5, "f32 pressure stiffness");
            let s32 = mooney_stress_hand(3.0f32, 0.5, &Matrix2::identity());
            assert!(s32.iter().all(|v| v.abs() < 1e-5));
        }
        let (xr, x) = random_axisym(&mut rng, false);
        let (_, f, k) = mooney_axisym_hand(3.0, 0.5, 0.1, &xr, &(x - xr));
        let (_, f32_, k32) = mooney_axisym_hand(3.0f32, 0.5, 0.1, &cast(&xr), &cast(&(x - xr)));
        assert_close(&back(&f32_), &f, 1e-3, "f32 axisym force");
        assert_close(&back(&k32), &k, 1e-3, "f32 axisym stiffness");
        let (q, l) = pressure_axisym_hand(1.5, &x);
        let (q32, l32) = pressure_axisym_hand(1.5f32, &cast(&x));
        assert_close(&back(&q32), &q, 1e-5, "f32 axisym pressure");
        assert_close(&back(&l32), &l, 1e-5, "f32 axisym pressure stiffness");
    }
}
