//! The aircraft as a tree of rigid bodies carrying point masses (docs/physics.md
//! section 2): the frozen [`Model`], and its evaluation at a configuration.
//!
//! Geometry convention: every body frame coincides with the aircraft body
//! frame F when all joint coordinates are zero, so joint axes and origins and
//! every point of a body are given in F at `q = 0`. At a configuration `q`,
//! a point `x0` of body `b` is at `T_b(q) x0`, with `T_b` the composition of
//! the joint motions on the path from the root to `b` (root-most first
//! applied last): `T_b = T_parent(b) o J_b(q_b)`, where `J_b(q)` rotates by
//! `q` about the joint's axis through its origin (revolute, right-hand rule)
//! or translates by `q` along the axis (prismatic).

mod eval;
mod loads;
mod masses;

pub(crate) use eval::{add, cross, dot, mat_mul, mat_vec, rotation, scale, sub};
pub use eval::{Configuration, ElementKinematics, MassSums, PointKinematics, Poses, Workspace};
pub use loads::{BodyMotion, GeneralizedForces, PointForces};
pub use masses::{point_masses_from_inertia, MIN_PRINCIPAL_MOMENT_FRACTION};

use crate::error::{CoreError, CoreResult};

/// Kind of a joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation by q (rad) about the axis, right-hand rule.
    Revolute,
    /// Translation by q (m) along the axis.
    Prismatic,
}

/// The joint that attaches a body to its parent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    pub kind: JointKind,
    /// Unit axis, in F at q = 0.
    pub axis: [f64; 3],
    /// A point on the axis, in F at q = 0, m.
    pub origin: [f64; 3],
}

/// A frozen aircraft tree: bodies in topological order (body 0 is the root,
/// every parent before its children), one joint per non-root body (joint
/// `j` attaches body `j + 1`), and point masses attached to bodies.
#[derive(Debug, Clone)]
pub struct Model {
    parent: Vec<usize>,
    joints: Vec<Joint>,
    /// For each body, the joints on the path from the root (root-most first).
    path: Vec<Vec<usize>>,
    /// ancestor_or_self[a][b]: joint a lies on the path of joint b's body.
    on_path: Vec<Vec<bool>>,
    element_body: Vec<usize>,
    element_mass: Vec<f64>,
    element_pos0: Vec<[f64; 3]>,
    total_mass: f64,
}

impl Model {
    /// Build a model.
    ///
    /// * `parent[b]` for bodies `b = 1..nb` (entry 0, the root, is ignored);
    ///   every parent index must be smaller than its child's.
    /// * `joints[b - 1]`: the joint of body `b`; axes are normalized here.
    /// * elements: body, mass (kg, > 0) and position in F at q = 0 (m).
    pub fn new(
        parent: &[usize],
        joints: &[Joint],
        element_body: &[usize],
        element_mass: &[f64],
        element_pos0: &[[f64; 3]],
    ) -> CoreResult<Self> {
        let nb = parent.len();
        if nb == 0 {
            return Err(CoreError::Shape {
                name: "parent",
                expected: "at least the root body".into(),
                got: "no bodies".into(),
            });
        }
        if joints.len() != nb - 1 {
            return Err(CoreError::Shape {
                name: "joints",
                expected: format!("{} joints (one per non-root body)", nb - 1),
                got: format!("{}", joints.len()),
            });
        }
        for b in 1..nb {
            if parent[b] >= b {
                return Err(CoreError::InvalidArgument {
                    name: "parent index",
                    value: parent[b] as f64,
                    rule: "bodies must be ordered so that every parent precedes its children",
                });
            }
        }
        let mut joints = joints.to_vec();
        for jt in joints.iter_mut() {
            crate::error::check_finite("joint axis", &jt.axis)?;
            crate::error::check_finite("joint origin", &jt.origin)?;
            let len = (jt.axis[0].powi(2) + jt.axis[1].powi(2) + jt.axis[2].powi(2)).sqrt();
            if len < 1e-12 {
                return Err(CoreError::InvalidArgument {
                    name: "joint axis length",
                    value: len,
                    rule: "a joint axis must be a non-zero vector",
                });
            }
            jt.axis = jt.axis.map(|x| x / len);
        }
        let ne = element_body.len();
        if element_mass.len() != ne || element_pos0.len() != ne {
            return Err(CoreError::Shape {
                name: "elements",
                expected: format!("{ne} masses and {ne} positions"),
                got: format!(
                    "{} masses and {} positions",
                    element_mass.len(),
                    element_pos0.len()
                ),
            });
        }
        crate::error::check_finite("element_mass", element_mass)?;
        for (e, (&b, &m)) in element_body.iter().zip(element_mass).enumerate() {
            if b >= nb {
                return Err(CoreError::InvalidArgument {
                    name: "element body",
                    value: b as f64,
                    rule: "every mass element must belong to a body of the model",
                });
            }
            if m < 0.0 {
                return Err(CoreError::InvalidArgument {
                    name: "element mass",
                    value: m,
                    rule: "masses must be >= 0 kg",
                });
            }
            crate::error::check_finite("element position", &element_pos0[e])?;
        }
        let mut path: Vec<Vec<usize>> = vec![Vec::new(); nb];
        for b in 1..nb {
            let mut p = path[parent[b]].clone();
            p.push(b - 1);
            path[b] = p;
        }
        let nj = nb - 1;
        let mut on_path = vec![vec![false; nj]; nj];
        for b in 1..nb {
            for &a in &path[b] {
                on_path[a][b - 1] = true;
            }
        }
        let total_mass = element_mass.iter().sum();
        Ok(Self {
            parent: parent.to_vec(),
            joints,
            path,
            on_path,
            element_body: element_body.to_vec(),
            element_mass: element_mass.to_vec(),
            element_pos0: element_pos0.to_vec(),
            total_mass,
        })
    }

    /// Number of bodies.
    pub fn n_bodies(&self) -> usize {
        self.parent.len()
    }

    /// Number of joints (= bodies - 1).
    pub fn n_joints(&self) -> usize {
        self.joints.len()
    }

    /// Number of mass elements.
    pub fn n_elements(&self) -> usize {
        self.element_mass.len()
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.total_mass
    }

    /// The joints.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Joints on the path from the root to body `b`, root-most first.
    pub fn path(&self, body: usize) -> &[usize] {
        &self.path[body]
    }

    /// Whether joint `a` is on the path of joint `b`'s body (a ancestor-or-equal of b).
    pub fn is_ancestor_or_self(&self, a: usize, b: usize) -> bool {
        self.on_path[a][b]
    }

    /// Element masses, kg.
    pub fn element_masses(&self) -> &[f64] {
        &self.element_mass
    }

    /// Element bodies.
    pub fn element_bodies(&self) -> &[usize] {
        &self.element_body
    }

    /// Element positions in F at q = 0, m.
    pub fn element_positions0(&self) -> &[[f64; 3]] {
        &self.element_pos0
    }
}
