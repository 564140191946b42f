//! STL collision meshes: where a URDF's `<mesh filename=…>` is ([`resolve`]), reading it
//! (binary and ASCII STL, [`parse_stl`]) and the signed distance and closest point of a
//! triangle mesh ([`TriMesh`]) in the shape's frame.
//!
//! A hand parser, not a crate: STL is a 50-byte record per triangle (binary) or
//! `vertex x y z` lines (ASCII); this needs no vertex indexing or normals from the file, and
//! keeps the workspace free of another dependency (a crates.io look-up for `stl_io` failed
//! from this machine when this was written).
//!
//! The sign of the distance is a generalized winding number (inside where it exceeds ½) on a
//! closed mesh (every edge shared by exactly two triangles, vertices welded by their exact
//! coordinates); an open mesh is unsigned: every point counts as outside.

use std::collections::HashMap;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use crate::collision::{CollisionShape, Geometry};

/// Why an STL file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The bytes are not an STL file.
    #[error("not an STL file: {0}")]
    Malformed(String),
}

/// A triangle mesh in its shape's frame (after the URDF's scale).
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    /// The triangles (degenerate ones dropped).
    pub triangles: Vec<[Vector3<f64>; 3]>,
    /// Whether every edge is shared by exactly two triangles (signed distance).
    pub closed: bool,
    /// Axis-aligned bounds.
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    /// Cumulative triangle areas (area-weighted sampling).
    cumulative: Vec<f64>,
}

impl TriMesh {
    /// The mesh of `triangles` (STL coordinates) scaled by `scale`; `None` without a
    /// non-degenerate triangle.
    #[must_use]
    pub fn new(triangles: &[[[f32; 3]; 3]], scale: [f64; 3]) -> Option<Self> {
        let s = Vector3::from(scale);
        let v = |p: [f32; 3]| {
            Vector3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])).component_mul(&s)
        };
        let mut tris = Vec::with_capacity(triangles.len());
        for t in triangles {
            let [a, b, c] = [v(t[0]), v(t[1]), v(t[2])];
            let area = (b - a).cross(&(c - a)).norm();
            if area > 0.0 && area.is_finite() {
                tris.push([a, b, c]);
            }
        }
        if tris.is_empty() {
            return None;
        }
        // Weld by exact coordinates; count undirected edges.
        let key = |p: &Vector3<f64>| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
        let mut ids: HashMap<[u64; 3], usize> = HashMap::new();
        let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
        for t in &tris {
            let mut i = [0usize; 3];
            for (slot, p) in i.iter_mut().zip(t) {
                let next = ids.len();
                *slot = *ids.entry(key(p)).or_insert(next);
            }
            for (a, b) in [(i[0], i[1]), (i[1], i[2]), (i[2], i[0])] {
                *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let closed = edges.values().all(|&c| c == 2);
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        let mut cumulative = Vec::with_capacity(tris.len());
        let mut total = 0.0;
        for t in &tris {
            for p in t {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            total += 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
            cumulative.push(total);
        }
        Some(Self {
            triangles: tris,
            closed,
            lo,
            hi,
            cumulative,
        })
    }

    /// The radius of a sphere about the shape's origin that holds the mesh.
    #[must_use]
    pub fn bounding_radius(&self) -> f64 {
        self.triangles
            .iter()
            .flatten()
            .map(nalgebra::Matrix::norm)
            .fold(0.0, f64::max)
    }

    /// The axis-aligned bounds `(lo, hi)`.
    #[must_use]
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        (self.lo, self.hi)
    }

    /// The nearest point of the surface to `q` and its distance.
    #[must_use]
    pub fn closest(&self, q: &Vector3<f64>) -> (Vector3<f64>, f64) {
        let mut best = (self.triangles[0][0], f64::INFINITY);
        for t in &self.triangles {
            let c = closest_on_triangle(q, &t[0], &t[1], &t[2]);
            let d2 = (c - q).norm_squared();
            if d2 < best.1 {
                best = (c, d2);
            }
        }
        (best.0, best.1.sqrt())
    }

    /// The generalized winding number of the mesh about `q` (1 inside a closed,
    /// outward-oriented mesh, 0 outside).
    #[must_use]
    pub fn winding_number(&self, q: &Vector3<f64>) -> f64 {
        let mut w = 0.0;
        for t in &self.triangles {
            let (a, b, c) = (t[0] - q, t[1] - q, t[2] - q);
            let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
            let num = a.dot(&b.cross(&c));
            let den = la * lb * lc + a.dot(&b) * lc + b.dot(&c) * la + c.dot(&a) * lb;
            w += 2.0 * num.atan2(den);
        }
        w / (4.0 * std::f64::consts::PI)
    }

    /// Signed distance of `q` to the surface: negative inside a closed mesh.
    #[must_use]
    pub fn signed_distance(&self, q: &Vector3<f64>) -> f64 {
        let (_, d) = self.closest(q);
        let outside_box = (0..3).any(|k| q[k] < self.lo[k] || q[k] > self.hi[k]);
        if self.closed && !outside_box && self.winding_number(q).abs() > 0.5 {
            -d
        } else {
            d
        }
    }

    /// A point on the surface and its triangle's unit normal (by the vertex order), chosen
    /// area-weighted by `u` (uniform in \[0, 1)) and placed in the triangle by `v`, `w`.
    #[must_use]
    pub fn sample(&self, u: f64, v: f64, w: f64) -> (Vector3<f64>, Vector3<f64>) {
        let total = self.cumulative.last().copied().unwrap_or(0.0);
        let k = self
            .cumulative
            .partition_point(|&c| c < u * total)
            .min(self.triangles.len() - 1);
        let [a, b, c] = self.triangles[k];
        let (mut s, mut t) = (v, w);
        if s + t > 1.0 {
            (s, t) = (1.0 - s, 1.0 - t);
        }
        let p = a + (b - a) * s + (c - a) * t;
        let n = (b - a).cross(&(c - a)).normalize();
        (p, n)
    }
}

/// The point of triangle `abc` nearest to `p` (Ericson, Real-Time Collision Detection 5.1.5).
fn closest_on_triangle(
    p: &Vector3<f64>,
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    c: &Vector3<f64>,
) -> Vector3<f64> {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(&ap);
    let d2 = ac.dot(&ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let d3 = ab.dot(&bp);
    let d4 = ac.dot(&bp);
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(&cp);
    let d6 = ac.dot(&cp);
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// The triangles of an STL file's bytes, binary or ASCII.
///
/// # Errors
/// [`MeshError::Malformed`] when the bytes are neither.
pub fn parse_stl(bytes: &[u8]) -> Result<Vec<[[f32; 3]; 3]>, MeshError> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let f =
                |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
            return Ok((0..n)
                .map(|t| {
                    let r = 84 + 50 * t + 12;
                    let v = |k: usize| [f(r + 12 * k), f(r + 12 * k + 4), f(r + 12 * k + 8)];
                    [v(0), v(1), v(2)]
                })
                .collect());
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        MeshError::Malformed("neither a binary STL (84 + 50 n bytes) nor ASCII text".into())
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err(MeshError::Malformed(
            "neither a binary STL (84 + 50 n bytes) nor ASCII starting with \"solid\"".into(),
        ));
    }
    let mut vertices = Vec::new();
    let mut tokens = text.split_ascii_whitespace();
    while let Some(tok) = tokens.next() {
        if tok == "vertex" {
            let mut p = [0f32; 3];
            for x in &mut p {
                let t = tokens
                    .next()
                    .ok_or_else(|| MeshError::Malformed("vertex without 3 numbers".into()))?;
                *x = t
                    .parse()
                    .map_err(|_| MeshError::Malformed(format!("vertex coordinate {t:?}")))?;
            }
            vertices.push(p);
        }
    }
    if vertices.is_empty() || vertices.len() % 3 != 0 {
        return Err(MeshError::Malformed(format!(
            "{} vertices (expected 3 per facet, at least one facet)",
            vertices.len()
        )));
    }
    Ok(vertices
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect())
}

/// The package folders to search: `explicit` (`--package-path`) first, then the
/// colon-separated `ros_package_path` (the environment's `ROS_PACKAGE_PATH`).
#[must_use]
pub fn package_dirs(explicit: &[PathBuf], ros_package_path: Option<&OsStr>) -> Vec<PathBuf> {
    let mut dirs = explicit.to_vec();
    if let Some(env) = ros_package_path {
        dirs.extend(std::env::split_paths(env).filter(|p| !p.as_os_str().is_empty()));
    }
    dirs
}

/// The file a mesh `uri` names: `package://NAME/rest` as DIR/NAME/rest, or DIR/rest when
/// DIR's last component is NAME, for the first DIR of `dirs` where it exists; `file://PATH`
/// as PATH; anything else relative to `urdf_dir`. `None` when no such file exists.
#[must_use]
pub fn resolve(uri: &str, urdf_dir: Option<&Path>, dirs: &[PathBuf]) -> Option<PathBuf> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let (name, rest) = rest.split_once('/')?;
        for d in dirs {
            let p = d.join(name).join(rest);
            if p.is_file() {
                return Some(p);
            }
            if d.file_name() == Some(OsStr::new(name)) {
                let p = d.join(rest);
                if p.is_file() {
                    return Some(p);
                }
            }
        }
        return None;
    }
    let p = match uri.strip_prefix("file://") {
        Some(path) => PathBuf::from(path),
        None => urdf_dir.map_or_else(|| PathBuf::from(uri), |d| d.join(uri)),
    };
    p.is_file().then_some(p)
}

/// Reads the STL file at `path` scaled by `scale`.
///
/// # Errors
/// The file cannot be read or is not an STL with a triangle.
pub fn read_stl(path: &Path, scale: [f64; 3]) -> Result<TriMesh, MeshError> {
    let bytes = std::fs::read(path).map_err(|source| MeshError::Io {
        path: path.to_owned(),
        source,
    })?;
    TriMesh::new(&parse_stl(&bytes)?, scale)
        .ok_or_else(|| MeshError::Malformed("no non-degenerate triangle".into()))
}

/// What became of one mesh of [`load_meshes`].
#[derive(Debug, Clone, PartialEq)]
pub enum MeshOutcome {
    /// Read: the file and its triangle count.
    Read {
        /// The file.
        path: PathBuf,
        /// Triangles.
        triangles: usize,
        /// Whether it is closed (signed distance).
        closed: bool,
    },
    /// No file found for the URI.
    NotFound,
    /// Found but unreadable (the message).
    Unreadable(String),
}

/// One mesh of [`load_meshes`].
#[derive(Debug, Clone, PartialEq)]
pub struct MeshLoad {
    /// Chain link (0-based).
    pub link: usize,
    /// The URDF link it belongs to.
    pub urdf_link: String,
    /// The URDF's filename.
    pub uri: String,
    /// What became of it.
    pub outcome: MeshOutcome,
}

impl std::fmt::Display for MeshLoad {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.outcome {
            MeshOutcome::Read {
                path,
                triangles,
                closed,
            } => write!(
                f,
                "mesh read: {} ({triangles} triangles, {}) from {}",
                self.uri,
                if *closed { "closed" } else { "open: unsigned" },
                path.display()
            ),
            MeshOutcome::NotFound => write!(f, "mesh not found: {}", self.uri),
            MeshOutcome::Unreadable(m) => write!(f, "mesh unreadable: {}: {m}", self.uri),
        }
    }
}

/// Reads every mesh of `collision` (per chain link) that is not read yet, resolved by
/// [`resolve`]; a mesh that is not found or not readable stays unread (the link keeps the
/// rule it had without it). One [`MeshLoad`] per mesh.
pub fn load_meshes(
    collision: &mut [Vec<CollisionShape>],
    urdf_dir: Option<&Path>,
    dirs: &[PathBuf],
) -> Vec<MeshLoad> {
    let mut out = Vec::new();
    for (i, shapes) in collision.iter_mut().enumerate() {
        for c in shapes {
            let Geometry::Mesh {
                filename,
                scale,
                mesh,
            } = &mut c.geometry
            else {
                continue;
            };
            if mesh.is_some() {
                continue;
            }
            let outcome = match resolve(filename, urdf_dir, dirs) {
                None => MeshOutcome::NotFound,
                Some(path) => match read_stl(&path, *scale) {
                    Ok(m) => {
                        let o = MeshOutcome::Read {
                            path,
                            triangles: m.triangles.len(),
                            closed: m.closed,
                        };
                        *mesh = Some(std::sync::Arc::new(m));
                        o
                    }
                    Err(e) => MeshOutcome::Unreadable(e.to_string()),
                },
            };
            out.push(MeshLoad {
                link: i,
                urdf_link: c.urdf_link.clone(),
                uri: filename.clone(),
                outcome,
            });
        }
    }
    out
}
