// The contact of a sphere with the flat floor z = 0 (an immovable partner of zero radius):
//   n = +z,  delta = R - z,  v_n = v_z,  v_t = (v_x - R w_y, v_y + R w_x, 0)
//   F_n from the model's NormalLaw, F_t and the spring from its TangentialLaw (mu |F_n|),
//   the floor a frozen flat partner: r_eff = R, m_eff = m (contact_partners.hpp)
//   F = F_t + F_n z,   T = -R n x F_t = (R F_ty, -R F_tx, 0)
// The lever arm is the full radius, as LAMMPS fix wall/gran (contact_forces.hpp says why).
// Written over a lane type L (scalar_lane.hpp), with the same laws as sphere_contact.hpp.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

template <class L>
struct FloorContact {
  L f_t[3];  ///< tangential force on the sphere (N); the force is f_t + f_n z
  L f_n;     ///< normal force (N)
  L t[2];    ///< torque on the sphere, x and y (N m; its z component is 0)
};

/// A sphere of radius R touching the floor with overlap delta = R - z > 0, velocity v,
/// spin w; the spring h (advanced in place if `update`), time step dt (s).
/// `partners`: {R, m}, read only by laws with kUsesPartners (hertz).
template <bool update, class M, class L>
GRANRT_CONTACT_INLINE void floor_contact(L radius, L delta, const L v[3], L wx, L wy, L h[3], L dt,
                                         const ContactCoefficients<L>& k, const ContactPartners<L>& partners,
                                         FloorContact<L>& o) {
  using Normal = NormalLaw<M::normal>;
  using Tangential = TangentialLaw<M::tangential>;
  const L n[3] = {L(0.0), L(0.0), L(1.0)};
  L gamma_t;
  o.f_n = Normal::force(k, partners, delta, v[2], gamma_t);
  const L wrx = radius * wx, wry = radius * wy;
  const L vt[3] = {v[0] - wry, v[1] + wrx, L(0.0)};
  Tangential::template apply<update>(n, vt, h, dt, k.k_t, k.inv_k_t, gamma_t, Tangential::coulomb_limit(k.mu, o.f_n),
                                     o.f_t);
  o.t[0] = radius * o.f_t[1];
  o.t[1] = -(radius * o.f_t[0]);
}

