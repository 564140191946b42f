//! Collision geometry of a chain link (the URDF's `<collision>` elements, [`crate::urdf`]), in
//! our joint frame i, and the signed distance of a point to a primitive (the placement's
//! "on its surface or a bracket from it").
//!
//! URDF conventions: a `box` is centred on its frame, `size` its full edge lengths; a
//! `cylinder` is centred on its frame along its z axis, `length` its full height; a `sphere`
//! is centred. A `mesh` is recorded by its `filename` and `scale`; the parser opens no file.
//! [`crate::mesh::load_meshes`] reads the STL files (as the placement does): a read mesh is a
//! surface like a primitive ([`CollisionShape::has_surface`]); robot.json never carries its
//! triangles.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::mesh::TriMesh;

fn unit_scale() -> [f64; 3] {
    [1.0; 3]
}

fn is_unit_scale(s: &[f64; 3]) -> bool {
    *s == [1.0; 3]
}

/// The shape of one collision element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Geometry {
    /// A box centred on its frame, full edge lengths `size` \[m\].
    Box {
        /// Edge lengths along x, y, z \[m\].
        size: [f64; 3],
    },
    /// A cylinder centred on its frame, along its z axis.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Full length along z \[m\].
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// A mesh: its file, its scale and, once read ([`crate::mesh::load_meshes`]), its
    /// triangles in the shape's frame (after the scale; never serialised).
    Mesh {
        /// The URDF's `filename`.
        filename: String,
        /// The URDF's `scale` (written only when not 1 1 1).
        #[serde(default = "unit_scale", skip_serializing_if = "is_unit_scale")]
        scale: [f64; 3],
        /// The triangles once read.
        #[serde(skip)]
        mesh: Option<Arc<TriMesh>>,
    },
}

/// One collision element of a chain link, in our frame i.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CollisionShape {
    /// The URDF link it belongs to (the chain link itself or one lumped onto it).
    pub urdf_link: String,
    /// The shape frame's rotation in frame i (rows).
    pub rotation: [[f64; 3]; 3],
    /// The shape frame's origin in frame i \[m\].
    pub position: [f64; 3],
    /// The shape.
    pub geometry: Geometry,
}

impl CollisionShape {
    /// Whether the shape is a primitive (box, cylinder, sphere), not a mesh.
    #[must_use]
    pub fn is_primitive(&self) -> bool {
        !matches!(self.geometry, Geometry::Mesh { .. })
    }

    /// Whether the shape has a known surface: a primitive or a mesh that was read.
    #[must_use]
    pub fn has_surface(&self) -> bool {
        !matches!(self.geometry, Geometry::Mesh { mesh: None, .. })
    }

    /// The mesh's triangles when it is a mesh that was read.
    #[must_use]
    pub fn mesh(&self) -> Option<&TriMesh> {
        match &self.geometry {
            Geometry::Mesh { mesh, .. } => mesh.as_deref(),
            _ => None,
        }
    }

    fn rotation_matrix(&self) -> Matrix3<f64> {
        let r = &self.rotation;
        Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        )
    }

    /// `x` (frame i) in the shape's frame.
    #[must_use]
    pub fn to_local(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.rotation_matrix().transpose() * (x - Vector3::from(self.position))
    }

    /// `y` (the shape's frame) in frame i.
    #[must_use]
    pub fn to_frame(&self, y: &Vector3<f64>) -> Vector3<f64> {
        self.rotation_matrix() * y + Vector3::from(self.position)
    }

    /// Signed distance of `x` (frame i) to the primitive's surface \[m\]: positive outside,
    /// negative inside (minus the depth to the nearest surface point; a mesh: inside only when
    /// closed, [`crate::mesh`]); `None` for a mesh not read.
    #[must_use]
    pub fn signed_distance(&self, x: &Vector3<f64>) -> Option<f64> {
        let q = self.to_local(x);
        match &self.geometry {
            Geometry::Sphere { radius } => Some(q.norm() - radius),
            Geometry::Box { size } => {
                let d = q.abs() - Vector3::from(*size) * 0.5;
                let outside = d.map(|v| v.max(0.0)).norm();
                let inside = d.max().min(0.0);
                Some(outside + inside)
            }
            Geometry::Cylinder { radius, length } => {
                let dr = q.xy().norm() - radius;
                let dz = q.z.abs() - length * 0.5;
                let outside = (dr.max(0.0).powi(2) + dz.max(0.0).powi(2)).sqrt();
                Some(outside + dr.max(dz).min(0.0))
            }
            Geometry::Mesh { mesh, .. } => mesh.as_ref().map(|m| m.signed_distance(&q)),
        }
    }

    /// The point of the primitive (frame i) nearest to `x` when `x` is outside or on it (the
    /// point itself inside; a mesh: always its nearest surface point); `None` for a mesh not
    /// read.
    #[must_use]
    pub fn closest_point(&self, x: &Vector3<f64>) -> Option<Vector3<f64>> {
        let q = self.to_local(x);
        let c = match &self.geometry {
            Geometry::Sphere { radius } => {
                let r = q.norm();
                if r <= *radius { q } else { q * (radius / r) }
            }
            Geometry::Box { size } => {
                let h = Vector3::from(*size) * 0.5;
                Vector3::new(
                    q.x.clamp(-h.x, h.x),
                    q.y.clamp(-h.y, h.y),
                    q.z.clamp(-h.z, h.z),
                )
            }
            Geometry::Cylinder { radius, length } => {
                let r = q.xy().norm();
                let s = if r > *radius { radius / r } else { 1.0 };
                let h = length * 0.5;
                Vector3::new(q.x * s, q.y * s, q.z.clamp(-h, h))
            }
            Geometry::Mesh { mesh, .. } => mesh.as_ref()?.closest(&q).0,
        };
        Some(self.to_frame(&c))
    }

    /// The radius of a sphere about the shape's origin that holds the primitive or the read
    /// mesh (0 for a mesh not read).
    #[must_use]
    pub fn bounding_radius(&self) -> f64 {
        match &self.geometry {
            Geometry::Sphere { radius } => *radius,
            Geometry::Box { size } => (Vector3::from(*size) * 0.5).norm(),
            Geometry::Cylinder { radius, length } => radius.hypot(length * 0.5),
            Geometry::Mesh { mesh, .. } => mesh.as_ref().map_or(0.0, |m| m.bounding_radius()),
        }
    }
}
