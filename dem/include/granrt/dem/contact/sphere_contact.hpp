// The contact of two spheres i (first) and j (second): geometry, relative velocity of
// the contact point, the normal and tangential laws, and the force and torque terms.
//   d = r_i - r_j (periodic image),  n = d / |d|,  delta = R_i + R_j - |d|
//   v_n = (v_i - v_j) . n,  v_t = (v_i - v_j) - v_n n - (R_i w_i + R_j w_j) x n
//   F_n from the model's NormalLaw, F_t and the spring from its TangentialLaw (mu |F_n|)
//   F_i = F_n n + F_t = -F_j,   c = -(n x F_t),   T_i = l_i c,  T_j = l_j c,
// with the lever arm l = R - delta / 2 to the middle of the overlap. The model M is a
// ModelTag<N, T> (contact_model.hpp); `partners` holds r_eff and m_eff, read only by laws with
// kUsesPartners (hertz). Written over a lane
// type L (scalar_lane.hpp): the portable force pass calls it with double, the AVX-512
// pass with Avx512Lane, so both compute the same bits.
#ifndef GRANRT_CONTACT_LAW_PASS
#error "part of the contact law: include granrt/dem/contact/contact_law.hpp"
#endif

template <class L>
struct SphereContact {
  L f[3];   ///< force on the first particle (N)
  L c[3];   ///< -(n x F_t) (N): the torque on a particle is lever_arm(R, delta) c
  L delta;  ///< overlap (m)
};

/// Distance from a sphere's centre of radius R to the middle of the overlap delta (m).
template <class L>
GRANRT_CONTACT_INLINE L lever_arm(L radius, L delta) {
  return radius - L(0.5) * delta;
}

/// One touching pair: d = (dx, dy, dz) with r2 = |d|^2 < rsum^2 = (R_i + R_j)^2,
/// vr = v_i - v_j, rw_first = R_i w_i, rw_second = R_j w_j, the spring h (advanced in
/// place if `update`), time step dt (s).
template <bool update, class M, class L>
GRANRT_CONTACT_INLINE void sphere_contact(L dx, L dy, L dz, L r2, L rsum, const L vr[3], const L rw_first[3],
                                          const L rw_second[3], L h[3], L dt, const ContactCoefficients<L>& k,
                                          const ContactPartners<L>& partners, SphereContact<L>& o) {
  using Normal = NormalLaw<M::normal>;
  using Tangential = TangentialLaw<M::tangential>;
  const L dist = sqrt(r2);
  const L inv = L(1.0) / dist;
  const L n[3] = {dx * inv, dy * inv, dz * inv};
  const L delta = rsum - dist;
  const L vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
  L gamma_t;
  const L fn = Normal::force(k, partners, delta, vn, gamma_t);
  const L wrx = rw_first[0] + rw_second[0], wry = rw_first[1] + rw_second[1], wrz = rw_first[2] + rw_second[2];
  const L vt[3] = {vr[0] - vn * n[0] - (wry * n[2] - wrz * n[1]), vr[1] - vn * n[1] - (wrz * n[0] - wrx * n[2]),
                   vr[2] - vn * n[2] - (wrx * n[1] - wry * n[0])};
  L ft[3];
  Tangential::template apply<update>(n, vt, h, dt, k.k_t, k.inv_k_t, gamma_t, Tangential::coulomb_limit(k.mu, fn), ft);
  o.f[0] = fn * n[0] + ft[0];
  o.f[1] = fn * n[1] + ft[1];
  o.f[2] = fn * n[2] + ft[2];
  o.c[0] = -(n[1] * ft[2] - n[2] * ft[1]);
  o.c[1] = -(n[2] * ft[0] - n[0] * ft[2]);
  o.c[2] = -(n[0] * ft[1] - n[1] * ft[0]);
  o.delta = delta;
}

