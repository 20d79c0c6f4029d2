//! Supports by set and component: fixed, prescribed at the load factor (or held), symmetry
//! planes with the rotated nodal frames they need; resolved into the constraints and frames of
//! the assembler, with every conflict named.
use super::error::BuildError;
use super::posed::ModelBuilder;
use super::records::Support;
use crate::model::layout::{Dof, Layout};
use crate::scalar::Float;
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// A held global dof: its displacement, whether it is held at every λ (else λ times it), and
/// the set that holds it.
pub(super) struct Hold {
    pub(super) value: f64,
    pub(super) at_every_lambda: bool,
    pub(super) set: String,
}

/// The supports resolved: every held dof, and the rotated frames (x dof, y dof, angle).
pub(super) struct Resolved {
    pub(super) held: BTreeMap<usize, Hold>,
    pub(super) frames: Vec<(usize, usize, f64)>,
}

impl Resolved {
    /// The constraints of the discrete model, (dof, displacement at λ = 1): a dof held at every λ
    /// is constrained to zero here and moved by [`Self::held_displacements`].
    pub(super) fn constraints<F: Float>(&self) -> Vec<(usize, F)> {
        self.held
            .iter()
            .map(|(&d, h)| (d, F::of(if h.at_every_lambda { 0.0 } else { h.value })))
            .collect()
    }

    /// The displacements held at every load factor, (dof, value).
    pub(super) fn held_displacements(&self) -> Vec<(usize, f64)> {
        self.held
            .iter()
            .filter(|(_, h)| h.at_every_lambda && h.value != 0.0)
            .map(|(&d, h)| (d, h.value))
            .collect()
    }

    /// Whether a global dof is held by any support.
    pub(super) fn holds(&self, dof: usize) -> bool {
        self.held.contains_key(&dof)
    }
}

impl<'a, F: Float + 'static> ModelBuilder<'a, F> {
    fn support(mut self, set: &str, support: Support<'a>) -> Self {
        self.supports
            .push((set.to_string(), support, self.at_every_lambda));
        self
    }

    /// Hold the listed components of every node of `set` at zero.
    pub fn fix(self, set: &str, dofs: &[Dof]) -> Self {
        self.support(set, Support::Fix(dofs.to_vec()))
    }

    /// Prescribe one component of every node of `set` to λ·`value` (to `value` at every λ
    /// inside [`Self::held`]).
    pub fn prescribe(self, set: &str, dof: Dof, value: f64) -> Self {
        self.support(set, Support::Prescribe(dof, value))
    }

    /// Prescribe the component `dof` of every node of `set` to λ·ū(X), a displacement that
    /// varies with the node's reference position X (a rim pulled radially, ū = εX, say).
    /// A non-finite value at any node is [`BuildError::NonFinite`]. Inside [`Self::held`], ū(X)
    /// at every λ.
    pub fn prescribe_with(
        self,
        set: &str,
        dof: Dof,
        value: impl Fn(Vector3<f64>) -> f64 + 'a,
    ) -> Self {
        self.support(set, Support::PrescribeField(dof, Box::new(value)))
    }

    /// A symmetry plane through the nodes of `set` with normal `normal`: no displacement along
    /// the normal. A normal along a coordinate axis fixes that component; an oblique normal in
    /// the x–y plane rotates the nodes' (x, y) frame (see [`Self::vertical_symmetry`]).
    pub fn symmetry_plane(mut self, set: &str, normal: [f64; 3]) -> Self {
        let [nx, ny, nz] = normal;
        let len = (nx * nx + ny * ny + nz * nz).sqrt();
        let bad = |reason| BuildError::Plane {
            set: set.to_string(),
            normal,
            reason,
        };
        if !(len.is_finite() && len > 0.0) {
            self.fail(bad("is zero or not finite"));
            return self;
        }
        let axes = [Dof::X, Dof::Y, Dof::Z];
        let nonzero: Vec<usize> = (0..3).filter(|&k| normal[k] != 0.0).collect();
        match nonzero[..] {
            [k] => self.fix(set, &[axes[k]]),
            _ if nz == 0.0 => self.vertical_symmetry(set, (-nx).atan2(ny)),
            _ => {
                self.fail(bad(
                    "is oblique out of the x–y plane (frames rotate about z only)",
                ));
                self
            }
        }
    }

    /// A symmetry plane that contains the z axis at angle `angle` (radians) from the x axis:
    /// every node of `set` gets an (x, y) frame rotated by `angle` and no displacement normal
    /// to the plane. Nodes whose x and y are both held anyway keep their plain frame.
    pub fn vertical_symmetry(mut self, set: &str, angle: f64) -> Self {
        if !angle.is_finite() {
            self.fail(BuildError::NonFinite {
                what: "symmetry plane angle",
                set: set.to_string(),
                value: angle,
            });
            return self;
        }
        self.support(set, Support::Frame(angle))
    }

    /// Every support resolved on the nodes of its set for a model of `layout`: the held dofs
    /// (two supports that hold one dof differently are [`BuildError::ConflictingSupport`]) and
    /// the rotated frames of the oblique symmetry planes.
    pub(super) fn resolve_supports(&self, layout: Layout) -> Result<Resolved, BuildError> {
        let k = layout.dofs_per_node();
        let mesh = self.mesh;
        // supports → constraints (dof, value, set) and frames
        let mut held: BTreeMap<usize, Hold> = BTreeMap::new();
        let mut frame_of: BTreeMap<usize, f64> = BTreeMap::new();
        let mut hold =
            |node: usize, dof: Dof, value: f64, every: bool, set: &str| -> Result<(), BuildError> {
                let c = layout.component(dof).ok_or(BuildError::NoSuchDof {
                    what: "support",
                    set: set.to_string(),
                    dof,
                    layout,
                })?;
                if !value.is_finite() {
                    return Err(BuildError::NonFinite {
                        what: "prescribed displacement",
                        set: set.to_string(),
                        value,
                    });
                }
                // zero is zero at every λ; any other value held at every λ differs from λ times it
                let every = every && value != 0.0;
                match held.get(&(k * node + c)) {
                    Some(h) if h.value == value && h.at_every_lambda != every => {
                        let (ramped_set, held_set) = if every {
                            (h.set.clone(), set.to_string())
                        } else {
                            (set.to_string(), h.set.clone())
                        };
                        Err(BuildError::RampedAndHeld {
                            node,
                            dof,
                            value,
                            ramped_set,
                            held_set,
                        })
                    }
                    Some(h) if h.value != value => Err(BuildError::ConflictingSupport {
                        node,
                        dof,
                        first: h.value,
                        first_set: h.set.clone(),
                        second: value,
                        second_set: set.to_string(),
                    }),
                    Some(_) => Ok(()),
                    None => {
                        held.insert(
                            k * node + c,
                            Hold {
                                value,
                                at_every_lambda: every,
                                set: set.to_string(),
                            },
                        );
                        Ok(())
                    }
                }
            };
        let mut frames_wanted: Vec<(usize, f64, String)> = Vec::new();
        for (set, s, every) in &self.supports {
            let nodes = self.nodes_of(set)?;
            match s {
                Support::Fix(dofs) => {
                    for &n in &nodes {
                        for &d in dofs {
                            hold(n, d, 0.0, false, set)?;
                        }
                    }
                }
                Support::Prescribe(d, v) => {
                    for &n in &nodes {
                        hold(n, *d, *v, *every, set)?;
                    }
                }
                Support::PrescribeField(d, v) => {
                    for &n in &nodes {
                        hold(n, *d, v(mesh.position(n)), *every, set)?;
                    }
                }
                Support::Frame(angle) => {
                    if layout != Layout::Spatial {
                        return Err(BuildError::NoSuchDof {
                            what: "symmetry plane",
                            set: set.clone(),
                            dof: Dof::Y,
                            layout,
                        });
                    }
                    frames_wanted.extend(nodes.iter().map(|&n| (n, *angle, set.clone())));
                }
            }
        }
        // a frame on a node whose x and y are both held at zero changes nothing: plain frame
        let mut frames = Vec::new();
        for (n, angle, set) in frames_wanted {
            let zero = |d: usize| held.get(&d).is_some_and(|h| h.value == 0.0);
            if zero(k * n) && zero(k * n + 1) {
                continue;
            }
            if let Some(&a) = frame_of.get(&n) {
                if a != angle {
                    return Err(BuildError::ConflictingSupport {
                        node: n,
                        dof: Dof::Y,
                        first: a,
                        first_set: "a symmetry plane".to_string(),
                        second: angle,
                        second_set: set,
                    });
                }
                continue;
            }
            if held.contains_key(&(k * n)) || held.contains_key(&(k * n + 1)) {
                // a support in x or y of a node on an oblique plane: in which frame?
                return Err(BuildError::ConflictingSupport {
                    node: n,
                    dof: Dof::X,
                    first: 0.0,
                    first_set: "a support in x or y".to_string(),
                    second: angle,
                    second_set: set,
                });
            }
            frame_of.insert(n, angle);
            held.insert(
                k * n + 1,
                Hold {
                    value: 0.0,
                    at_every_lambda: false,
                    set,
                },
            );
            frames.push((k * n, k * n + 1, angle));
        }
        Ok(Resolved { held, frames })
    }
}
