// mjship.planar_hull: paper B's surge-sway-yaw ship model as a MuJoCo passive plugin.
//
// The plugin is attached to the hull body (joints: slide x, slide y, hinge z, in this
// order) and configured with the model's totals (MJCF <config> / MjSpec config):
//   m11 m22 [kg], m33 [kg m^2]            rigid + added mass (paper B eq. 1)
//   d11 d22 [kg/s], d33 [kg m^2/s]        linear damping
//   d11q d22q [kg/m], d33q [kg m^2]       quadratic damping (optional, default 0)
//   actuators                             names of the surge-force and yaw-moment actuators
//
// At every evaluation of the passive forces (every stage of MuJoCo's integrator) it
//   1. forms nu = [u, v, r] from qpos/qvel and the control load tau = [Tu, 0, Tr] from the
//      two actuators' forces (MuJoCo's own formula: gain * clamped ctrl, force limits);
//   2. reads the environment wrench the user wrote to xfrc_applied of the hull body
//      (world frame, at the centre of mass) as the body-frame load [X, Y, N], and the
//      world-frame current [Vx, Vy] [m/s] from its two plugin-state slots;
//   3. evaluates the model's acceleration qacc* (mjship.core.dynamics.PlanarShip, same formulas);
//   4. sets the hull dofs' passive force to M qacc* + c(q, qvel) - qfrc_actuator
//      - qfrc_applied - J' xfrc_applied, so that MuJoCo's forward dynamics
//      M qacc = qfrc_passive + qfrc_actuator + qfrc_applied + J' xfrc_applied - c
//      returns qacc = qacc* (to round-off).  M and the transmission are ready (mj_fwdPosition);
//      c is recomputed with mj_rne because mj_fwdVelocity computes qfrc_bias after mj_passive,
//      and the actuator force is formed here because mj_fwdActuation runs after mj_passive.
// The hull dofs' passive force is assigned, not added: passive plugins run after MuJoCo's
// own spring/damper/fluid terms, so the total on these dofs is the model's, whatever else
// the MJCF declares.

#include "hull_common.h"

#define NAME "mjship.planar_hull"
#define NATTR 10
static const char* kAttributes[NATTR] = {"m11", "m22", "m33", "d11", "d22", "d33",
                                         "d11q", "d22q", "d33q", "actuators"};

typedef struct {
  mjtNum m11, m22, m33, d11, d22, d33, d11q, d22q, d33q;
  int body;          // hull body id
  int qadr[3];       // qpos addresses of x, y, yaw
  int dadr[3];       // dof addresses of x, y, yaw
  int act[2];        // actuator ids: surge force, yaw moment
  int stateadr;      // plugin_state address: current [Vx, Vy]
} Hull;

static int hull_init(const mjModel* m, mjData* d, int instance) {
  Hull* h = (Hull*)calloc(1, sizeof(Hull));
  if (!h) return -1;
  mjtNum* p[9] = {&h->m11, &h->m22, &h->m33, &h->d11, &h->d22, &h->d33,
                  &h->d11q, &h->d22q, &h->d33q};
  for (int k = 0; k < 9; k++) {
    if (hull_read_number(m, instance, NAME, kAttributes[k], k < 6, HULL_NONNEGATIVE, p[k])) goto fail;
  }
  if (h->m11 <= 0 || h->m22 <= 0 || h->m33 <= 0) {
    mju_warning(NAME ": m11, m22, m33 must be positive");
    goto fail;
  }
  static const int types[3] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  static const int axes[3] = {0, 1, 2};
  h->body = hull_find_body(m, instance, NAME, 3, types, axes, "x, y, yaw",
                           "slide x, slide y, hinge z (unit axes)", h->qadr, h->dadr);
  if (h->body < 0) goto fail;
  if (hull_find_actuators(m, instance, NAME, "the surge and yaw actuators", 0, h->act)) goto fail;
  h->stateadr = m->plugin_stateadr[instance];
  d->plugin_data[instance] = (uintptr_t)h;
  return 0;
fail:
  free(h);
  return -1;
}

// destroy, copy; 2 state slots: the current [Vx, Vy], none at reset
HULL_DATA_CALLBACKS(hull, Hull, 2)

static void hull_compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  if (!(capability_bit & mjPLUGIN_PASSIVE)) return;
  const Hull* h = (const Hull*)d->plugin_data[instance];
  const mjtNum psi = d->qpos[h->qadr[2]];
  const mjtNum xd = d->qvel[h->dadr[0]], yd = d->qvel[h->dadr[1]], r = d->qvel[h->dadr[2]];
  const mjtNum c = cos(psi), s = sin(psi);
  const mjtNum u = c * xd + s * yd, v = -s * xd + c * yd;

  mjtNum force[2];
  for (int k = 0; k < 2; k++) force[k] = hull_actuator_force(m, d, h->act[k]);
  const mjtNum* w = d->xfrc_applied + 6 * h->body;  // environment wrench, world frame, at COM
  const mjtNum fu = c * w[0] + s * w[1], fv = -s * w[0] + c * w[1], fr = w[5];
  const mjtNum* cur = d->plugin_state + h->stateadr;
  const mjtNum uc = c * cur[0] + s * cur[1], vc = -s * cur[0] + c * cur[1];

  // Paper B eq. 1 on nu_r = nu - nu_c plus nu_c_dot (mjship.core.dynamics.PlanarShip._nu_dot).
  const mjtNum ur = u - uc, vr = v - vc;
  const mjtNum ud = (h->m22 * vr * r - (h->d11 + h->d11q * fabs(ur)) * ur + force[0] + fu) / h->m11
                    + r * vc;
  const mjtNum vd = (-h->m11 * ur * r - (h->d22 + h->d22q * fabs(vr)) * vr + fv) / h->m22 - r * uc;
  const mjtNum rd = ((h->m11 - h->m22) * ur * vr - (h->d33 + h->d33q * fabs(r)) * r + force[1] + fr)
                    / h->m33;
  // d/dt (R(psi) [u, v], r)  (mjship.core.dynamics._planar_qacc)
  const mjtNum qacc[3] = {c * ud - s * vd - r * yd, s * ud + c * vd + r * xd, rd};

  hull_set_passive(m, d, 3, h->dadr, qacc, 2, h->act, force);
}

PLUGIN_LIB_INIT(mjship_planar_hull) {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = NAME;
  plugin.capabilityflags |= mjPLUGIN_PASSIVE;
  plugin.nattribute = NATTR;
  plugin.attributes = kAttributes;
  plugin.nstate = hull_nstate;
  plugin.init = hull_init;
  plugin.destroy = hull_destroy;
  plugin.copy = hull_copy;
  plugin.reset = hull_reset;
  plugin.compute = hull_compute;
  mjp_registerPlugin(&plugin);
}
