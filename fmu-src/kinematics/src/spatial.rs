//! Minimal spatial (Plücker) algebra on fixed-size types, Featherstone's conventions with the
//! angular part first: motion `m = [ω; v]`, force `f = [n; f]`.
//!
//! A joint's transform from parent frame λ to child frame i is given by `E = ^iR_λ` and `r`,
//! the child origin written in the parent frame: `^iX_λ = [E, 0; −E r×, E]`. The general
//! transforms and the motion cross product serve the tests' oracle (the textbook ABA the
//! structured one is checked against) and are compiled for the tests only; the algorithms
//! use the structured forms of `crate::algorithms`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::LinkInertia;

/// `v×` as a matrix.
#[inline]
pub(crate) fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    #[rustfmt::skip]
    let m = Matrix3::new(
        0.0, -v.z,  v.y,
        v.z,  0.0, -v.x,
       -v.y,  v.x,  0.0,
    );
    m
}

#[inline]
fn ang(m: &Vector6<f64>) -> Vector3<f64> {
    m.fixed_rows::<3>(0).into_owned()
}

#[inline]
fn lin(m: &Vector6<f64>) -> Vector3<f64> {
    m.fixed_rows::<3>(3).into_owned()
}

#[inline]
pub(crate) fn join(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// Spatial inertia at the link frame origin:
/// `[I_c + m c× c×ᵀ, m c×; m c×ᵀ, m 1]`.
pub(crate) fn spatial_inertia(link: &LinkInertia) -> Matrix6<f64> {
    let m = link.mass;
    let cx = skew(&link.com);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(link.inertia_com + m * cx * cx.transpose()));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(m * cx));
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(m * cx.transpose()));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&Matrix3::from_diagonal_element(m));
    out
}

/// `^iX_λ m`: a motion vector from the parent into the child frame.
#[cfg(test)]
#[inline]
pub(crate) fn motion_to_child(
    e: &Matrix3<f64>,
    r: &Vector3<f64>,
    m: &Vector6<f64>,
) -> Vector6<f64> {
    let w = ang(m);
    let v = lin(m);
    join(&(e * w), &(e * (v - r.cross(&w))))
}

/// `^iX_λᵀ f`: a force vector from the child into the parent frame.
#[cfg(test)]
#[inline]
pub(crate) fn force_to_parent(
    e: &Matrix3<f64>,
    r: &Vector3<f64>,
    f: &Vector6<f64>,
) -> Vector6<f64> {
    let n = e.tr_mul(&ang(f));
    let fl = e.tr_mul(&lin(f));
    join(&(n + r.cross(&fl)), &fl)
}

/// `^iX_λᵀ I ^iX_λ`: a (symmetric) spatial or articulated inertia from the child into the
/// parent frame, by blocks `I = [A, B; Bᵀ, M]`.
#[cfg(test)]
pub(crate) fn inertia_to_parent(
    e: &Matrix3<f64>,
    r: &Vector3<f64>,
    i: &Matrix6<f64>,
) -> Matrix6<f64> {
    let rot = e.transpose();
    let a = rot * i.fixed_view::<3, 3>(0, 0) * e;
    let b = rot * i.fixed_view::<3, 3>(0, 3) * e;
    let m = rot * i.fixed_view::<3, 3>(3, 3) * e;
    let rx = skew(r);
    let b_new = b + rx * m;
    let a_new = a + rx * b.transpose() - b_new * rx;
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a_new);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b_new);
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&b_new.transpose());
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&m);
    out
}

/// `v ×m m` (motion cross product).
#[cfg(test)]
#[inline]
pub(crate) fn cross_motion(v: &Vector6<f64>, m: &Vector6<f64>) -> Vector6<f64> {
    let (w, vl) = (ang(v), lin(v));
    let (mw, mv) = (ang(m), lin(m));
    join(&w.cross(&mw), &(w.cross(&mv) + vl.cross(&mw)))
}

/// `v ×f f` (force cross product).
#[inline]
pub(crate) fn cross_force(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (w, vl) = (ang(v), lin(v));
    let (n, fl) = (ang(f), lin(f));
    join(&(w.cross(&n) + vl.cross(&fl)), &w.cross(&fl))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    /// The explicit 6×6 Plücker matrix `[E, 0; −E r×, E]`.
    fn plucker(e: &Matrix3<f64>, r: &Vector3<f64>) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(e);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(e);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-e * skew(r)));
        x
    }

    #[test]
    fn block_transforms_match_explicit_plucker_matrices() {
        let e = Rotation3::from_euler_angles(0.3, -1.1, 2.0).into_inner();
        let r = Vector3::new(0.1, -0.4, 0.25);
        let x = plucker(&e, &r);
        let m = Vector6::new(0.3, -0.2, 1.5, 2.0, -0.7, 0.1);
        let f = Vector6::new(-1.0, 0.4, 0.9, 3.0, 0.2, -2.5);
        assert!((motion_to_child(&e, &r, &m) - x * m).norm() < 1e-14);
        assert!((force_to_parent(&e, &r, &f) - x.transpose() * f).norm() < 1e-14);
        // A general symmetric 6×6 (not a rigid-body inertia) exercises all blocks.
        let g = Matrix6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 - 1.3 + (i + j) as f64 * 0.1);
        let sym = g + g.transpose();
        let expected = x.transpose() * sym * x;
        assert!((inertia_to_parent(&e, &r, &sym) - expected).norm() < 1e-12);
    }

    #[test]
    fn cross_products_match_their_matrices() {
        let v = Vector6::new(0.3, -0.2, 1.5, 2.0, -0.7, 0.1);
        let (w, vl) = (ang(&v), lin(&v));
        let mut crm = Matrix6::zeros();
        crm.fixed_view_mut::<3, 3>(0, 0).copy_from(&skew(&w));
        crm.fixed_view_mut::<3, 3>(3, 3).copy_from(&skew(&w));
        crm.fixed_view_mut::<3, 3>(3, 0).copy_from(&skew(&vl));
        let crf = -crm.transpose();
        let m = Vector6::new(-1.0, 0.4, 0.9, 3.0, 0.2, -2.5);
        assert!((cross_motion(&v, &m) - crm * m).norm() < 1e-14);
        assert!((cross_force(&v, &m) - crf * m).norm() < 1e-14);
    }

    #[test]
    fn spatial_inertia_gives_kinetic_energy_of_the_body() {
        // ½ vᵀ I v equals ½ m |v_c|² + ½ ωᵀ I_c ω with v_c = v + ω × c.
        let link = LinkInertia {
            mass: 2.5,
            com: Vector3::new(0.1, -0.05, 0.2),
            inertia_com: Matrix3::new(
                0.03, 0.001, -0.002, 0.001, 0.02, 0.0005, -0.002, 0.0005, 0.025,
            ),
        };
        let w = Vector3::new(0.4, -1.2, 0.8);
        let v = Vector3::new(0.3, 0.1, -0.6);
        let vc = v + w.cross(&link.com);
        let t_expected = 0.5 * link.mass * vc.norm_squared() + 0.5 * w.dot(&(link.inertia_com * w));
        let s = join(&w, &v);
        let t = 0.5 * s.dot(&(spatial_inertia(&link) * s));
        assert!((t - t_expected).abs() < 1e-14);
    }
}
