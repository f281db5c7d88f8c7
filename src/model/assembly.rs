//! The assembly rule of MODEL.md 2.1: bodies, connections and tires → M, C, K.
//!
//! A vehicle is a [`Layout`]: a list of bodies (each a vertical DOF and, for a rigid beam, a
//! pitch DOF), spring–damper [`Connection`]s between points on two bodies, and [`Tire`]s that
//! tie a wheel body to the road. Any user-defined layout assembles with the same code.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::error::{non_negative, positive, Error, Result};

/// A rigid body of the plane model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Name used in outputs ("seat", "body", "front wheel" …).
    pub name: String,
    /// Mass, kg (> 0).
    pub mass: f64,
    /// Pitch inertia about the body's CG, kg·m² (> 0), or `None` for a point mass (no pitch DOF).
    pub inertia: Option<f64>,
}

/// A point on a body: the body's index in [`Layout::bodies`] and the longitudinal offset ξ of the
/// point from that body's CG, metres, positive forward.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Index of the body.
    pub body: usize,
    /// ξ, metres (ignored for a body without pitch DOF).
    pub offset: f64,
}

/// A linear spring and viscous damper from point `a` to point `b`; elongation δ = g·q with
/// g = +1 at z_a, +ξ_a at θ_a, −1 at z_b, −ξ_b at θ_b.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Connection {
    /// Name ("front suspension" …).
    pub name: String,
    /// Upper point (δ > 0 when it moves up relative to `b`).
    pub a: Point,
    /// Lower point.
    pub b: Point,
    /// Stiffness, N/m (> 0).
    pub stiffness: f64,
    /// Damping, N·s/m (≥ 0).
    pub damping: f64,
}

/// A tire between a wheel body and the road point under it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tire {
    /// Name ("front tire" …).
    pub name: String,
    /// Index of the wheel body (a point mass).
    pub wheel: usize,
    /// Distance of the contact point behind the front contact, metres (≥ 0): its road input
    /// is delayed by `lag / V`.
    pub lag: f64,
    /// Radial stiffness, N/m (> 0).
    pub stiffness: f64,
    /// Damping, N·s/m (≥ 0).
    pub damping: f64,
}

/// A plane vehicle: bodies, connections, tires.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Bodies; DOFs are numbered in this order (z, then θ when the body has inertia).
    pub bodies: Vec<Body>,
    /// Spring–damper connections.
    pub connections: Vec<Connection>,
    /// Tires (the road inputs, in this order).
    pub tires: Vec<Tire>,
}

/// The assembled equations M q̈ + C q̇ + K q = K_t u + C_t u̇, u = road heights under the tires.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembled {
    /// Diagonal of M (kg or kg·m²).
    pub mass: DVector<f64>,
    /// Damping matrix C, N·s/m (and N·m·s/rad …).
    pub damping: DMatrix<f64>,
    /// Stiffness matrix K.
    pub stiffness: DMatrix<f64>,
    /// K_t: n × n_tires, column j has k_t at the wheel DOF of tire j.
    pub tire_stiffness: DMatrix<f64>,
    /// C_t: n × n_tires.
    pub tire_damping: DMatrix<f64>,
    /// DOF index of each body's z.
    pub z_dof: Vec<usize>,
    /// DOF index of each body's θ (None for point masses).
    pub theta_dof: Vec<Option<usize>>,
}

impl Assembled {
    /// Number of DOFs.
    pub fn dofs(&self) -> usize {
        self.mass.len()
    }

    /// The connection vector g of a connection (δ = g·q).
    pub fn connection_vector(&self, a: Point, b: Point) -> DVector<f64> {
        let mut g = DVector::zeros(self.dofs());
        g[self.z_dof[a.body]] += 1.0;
        if let Some(t) = self.theta_dof[a.body] {
            g[t] += a.offset;
        }
        g[self.z_dof[b.body]] -= 1.0;
        if let Some(t) = self.theta_dof[b.body] {
            g[t] -= b.offset;
        }
        g
    }

    /// Displacement (up) of a point: z + ξθ, as a row vector over the DOFs.
    pub fn point_vector(&self, p: Point) -> DVector<f64> {
        let mut g = DVector::zeros(self.dofs());
        g[self.z_dof[p.body]] = 1.0;
        if let Some(t) = self.theta_dof[p.body] {
            g[t] = p.offset;
        }
        g
    }
}

impl Layout {
    /// Checks every value and index; errors name the element.
    pub fn validate(&self) -> Result<()> {
        if self.bodies.is_empty() {
            return Err(Error::invalid(
                "bodies",
                0.0,
                "a vehicle needs at least one body",
            ));
        }
        for b in &self.bodies {
            positive(&format!("{}.mass", b.name), b.mass)?;
            if let Some(i) = b.inertia {
                positive(&format!("{}.inertia", b.name), i)?;
            }
        }
        let nb = self.bodies.len();
        for c in &self.connections {
            for p in [c.a, c.b] {
                if p.body >= nb {
                    return Err(Error::invalid(
                        format!("{}.body", c.name),
                        p.body as f64,
                        format!("no such body (there are {nb})"),
                    ));
                }
                crate::error::finite(&format!("{}.offset", c.name), p.offset)?;
            }
            if c.a.body == c.b.body {
                return Err(Error::invalid(
                    format!("{}.body", c.name),
                    c.a.body as f64,
                    "a connection must join two different bodies",
                ));
            }
            positive(&format!("{}.stiffness", c.name), c.stiffness)?;
            non_negative(&format!("{}.damping", c.name), c.damping)?;
        }
        for t in &self.tires {
            if t.wheel >= nb {
                return Err(Error::invalid(
                    format!("{}.wheel", t.name),
                    t.wheel as f64,
                    format!("no such body (there are {nb})"),
                ));
            }
            non_negative(&format!("{}.lag", t.name), t.lag)?;
            positive(&format!("{}.stiffness", t.name), t.stiffness)?;
            non_negative(&format!("{}.damping", t.name), t.damping)?;
        }
        Ok(())
    }

    /// Applies the assembly rule: K += k g gᵀ, C += c g gᵀ per connection; tires on the wheel
    /// diagonals and in the input matrices; M diagonal.
    pub fn assemble(&self) -> Result<Assembled> {
        self.validate()?;
        let mut z_dof = Vec::with_capacity(self.bodies.len());
        let mut theta_dof = Vec::with_capacity(self.bodies.len());
        let mut masses = Vec::new();
        for b in &self.bodies {
            z_dof.push(masses.len());
            masses.push(b.mass);
            match b.inertia {
                Some(i) => {
                    theta_dof.push(Some(masses.len()));
                    masses.push(i);
                }
                None => theta_dof.push(None),
            }
        }
        let n = masses.len();
        let nt = self.tires.len();
        let mut asm = Assembled {
            mass: DVector::from_vec(masses),
            damping: DMatrix::zeros(n, n),
            stiffness: DMatrix::zeros(n, n),
            tire_stiffness: DMatrix::zeros(n, nt),
            tire_damping: DMatrix::zeros(n, nt),
            z_dof,
            theta_dof,
        };
        for c in &self.connections {
            let g = asm.connection_vector(c.a, c.b);
            let ggt = &g * g.transpose();
            asm.stiffness += &ggt * c.stiffness;
            asm.damping += &ggt * c.damping;
        }
        for (j, t) in self.tires.iter().enumerate() {
            let w = asm.z_dof[t.wheel];
            asm.stiffness[(w, w)] += t.stiffness;
            asm.damping[(w, w)] += t.damping;
            asm.tire_stiffness[(w, j)] = t.stiffness;
            asm.tire_damping[(w, j)] = t.damping;
        }
        Ok(asm)
    }
}
