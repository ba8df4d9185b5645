// mjship.otter_hull: the Otter USV's surge-sway-yaw model as a MuJoCo passive plugin.
//
// The model is mjship.vessels.otter.dynamics.OtterDynamics (Fossen 2021, otter.py): full
// 3x3 mass matrix with the centre of gravity off the body origin CO, rigid-body and added-mass
// Coriolis on the relative velocity, linear and quadratic yaw damping, strip-theory cross-flow
// drag, relative-velocity current and two propellers' differential thrust.  It is attached to
// the hull body (joints: slide x, slide y, hinge z, in this order) and configured with
// (MJCF <config> / MjSpec config; numbers in SI units, about CO, mjship's axes x fwd, y port):
//   minv        9 numbers: the rows of (M_RB + M_A)^-1 for nu = [u, v, r]
//   mass        rigid mass m [kg];  xg yg: centre of gravity from CO [m]
//   a11 a22     added mass -X_udot, -Y_vdot [kg] (the added-mass Coriolis C_A)
//   d11 d22 [kg/s], d33 [kg m^2/s]   linear damping;  d33q [kg m^2]: quadratic yaw damping
//   cf          1/2 rho T C_D dx of one cross-flow strip [kg/m^2]
//   strips      the strips' midpoints x from CO [m] (1 to 128 numbers)
//   arm         lateral distance y_p of each propeller from the centre line [m]
//   actuators   names of the port and starboard thrust actuators
//
// At every evaluation of the passive forces (every stage of MuJoCo's integrator) it
//   1. forms nu = [u, v, r] from qpos/qvel and the thrusts [T_p, T_s] from the two actuators'
//      forces (MuJoCo's own formula: gain * clamped ctrl, force limits), the model's control
//      load tau = [T_p + T_s, 0, y_p (T_s - T_p)];
//   2. reads the environment wrench the user wrote to xfrc_applied of the hull body (world
//      frame, at the centre of mass) as the body-frame load about CO,
//      [X, Y] = R(psi)' F and N = M_z + g_x Y - g_y X with (g_x, g_y) the body's COM offset
//      (body_ipos), and the world-frame current [Vx, Vy] [m/s] from its two plugin-state slots;
//   3. evaluates the model's acceleration qacc* (OtterDynamics.qacc_from_state, same formulas);
//   4. sets the hull dofs' passive force to M qacc* + c(q, qvel) - qfrc_actuator
//      - qfrc_applied - J' xfrc_applied, so that MuJoCo's forward dynamics returns qacc = qacc*
//      (to round-off), as mjship.planar_hull does (see planar_hull.c for why each term).
// The actuators keep acting through their own transmission (the propeller sites); the plugin
// only makes the total on the hull dofs the model's.

#include "hull_common.h"

#define NAME "mjship.otter_hull"
#define MAXSTRIPS 128
#define NATTR 14
static const char* kAttributes[NATTR] = {"minv", "mass", "xg", "yg", "a11", "a22",    "d11",
                                         "d22",  "d33",  "d33q", "cf", "arm", "strips", "actuators"};

typedef struct {
  mjtNum minv[9];
  mjtNum mass, xg, yg, a11, a22, d11, d22, d33, d33q, cf, arm;
  mjtNum strips[MAXSTRIPS];
  int nstrips;
  int body;          // hull body id
  int qadr[3];       // qpos addresses of x, y, yaw
  int dadr[3];       // dof addresses of x, y, yaw
  int act[2];        // actuator ids: port, starboard thrust
  int stateadr;      // plugin_state address: current [Vx, Vy]
} Otter;

static int read_one(const mjModel* m, int instance, const char* key, int nonnegative, mjtNum* out) {
  if (hull_read_numbers(m, instance, NAME, key, out, 1) != 1) {
    mju_warning(NAME ": config '%s' must be one number", key);
    return -1;
  }
  if (nonnegative && *out < 0) {
    mju_warning(NAME ": config '%s' must be non-negative", key);
    return -1;
  }
  return 0;
}

static int otter_init(const mjModel* m, mjData* d, int instance) {
  Otter* h = (Otter*)calloc(1, sizeof(Otter));
  if (!h) return -1;
  if (hull_read_numbers(m, instance, NAME, "minv", h->minv, 9) != 9) {
    mju_warning(NAME ": config 'minv' must be the 9 entries of the inverse mass matrix");
    goto fail;
  }
  const char* keys[11] = {"mass", "xg", "yg", "a11", "a22", "d11", "d22", "d33", "d33q", "cf", "arm"};
  mjtNum* p[11] = {&h->mass, &h->xg, &h->yg, &h->a11, &h->a22, &h->d11,
                   &h->d22,  &h->d33, &h->d33q, &h->cf, &h->arm};
  for (int k = 0; k < 11; k++) {
    if (read_one(m, instance, keys[k], k != 1 && k != 2, p[k])) goto fail;
  }
  h->nstrips = hull_read_numbers(m, instance, NAME, "strips", h->strips, MAXSTRIPS);
  if (h->nstrips < 1) goto fail;
  static const int types[3] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  static const int axes[3] = {0, 1, 2};
  h->body = hull_find_body(m, instance, NAME, 3, types, axes, "x, y, yaw",
                           "slide x, slide y, hinge z (unit axes)", h->qadr, h->dadr);
  if (h->body < 0) goto fail;
  if (hull_find_actuators(m, instance, NAME, "the port and starboard thrust actuators", 0, h->act)) {
    goto fail;
  }
  h->stateadr = m->plugin_stateadr[instance];
  d->plugin_data[instance] = (uintptr_t)h;
  return 0;
fail:
  free(h);
  return -1;
}

// destroy, copy; 2 state slots: the current [Vx, Vy], none at reset
HULL_DATA_CALLBACKS(otter, Otter, 2)

static void otter_compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  if (!(capability_bit & mjPLUGIN_PASSIVE)) return;
  const Otter* h = (const Otter*)d->plugin_data[instance];
  const mjtNum psi = d->qpos[h->qadr[2]];
  const mjtNum xd = d->qvel[h->dadr[0]], yd = d->qvel[h->dadr[1]], r = d->qvel[h->dadr[2]];
  const mjtNum c = cos(psi), s = sin(psi);
  const mjtNum u = c * xd + s * yd, v = -s * xd + c * yd;

  const mjtNum tp = hull_actuator_force(m, d, h->act[0]), ts = hull_actuator_force(m, d, h->act[1]);
  // environment wrench (world frame, at the COM) as the body-frame load about CO
  const mjtNum* w = d->xfrc_applied + 6 * h->body;
  const mjtNum* g = m->body_ipos + 3 * h->body;
  const mjtNum fx = c * w[0] + s * w[1], fy = -s * w[0] + c * w[1];
  const mjtNum fn = w[5] + (g[0] * fy - g[1] * fx);
  const mjtNum* cur = d->plugin_state + h->stateadr;
  const mjtNum uc = c * cur[0] + s * cur[1], vc = -s * cur[0] + c * cur[1];

  // OtterDynamics.qacc_from_state: the model on nu_r = nu - nu_c, plus nu_c_dot
  const mjtNum ur = u - uc, vr = v - vc;
  mjtNum ycf = 0, ncf = 0;  // strip-theory cross-flow drag, midpoint rule
  for (int k = 0; k < h->nstrips; k++) {
    const mjtNum x = h->strips[k], ws = vr + x * r;
    const mjtNum drag = -h->cf * fabs(ws) * ws;
    ycf += drag;
    ncf += drag * x;
  }
  const mjtNum m0 = h->mass;
  const mjtNum f0 = m0 * r * (vr + h->xg * r) + h->a22 * vr * r - h->d11 * ur + tp + ts + fx;
  const mjtNum f1 = -m0 * r * (ur - h->yg * r) - h->a11 * ur * r - h->d22 * vr + ycf + fy;
  const mjtNum f2 = -m0 * r * (h->xg * ur + h->yg * vr) - h->d33 * r - h->d33q * fabs(r) * r + ncf +
                    h->arm * (ts - tp) + fn;
  const mjtNum* a = h->minv;
  const mjtNum ud = a[0] * f0 + a[1] * f1 + a[2] * f2 + r * vc;
  const mjtNum vd = a[3] * f0 + a[4] * f1 + a[5] * f2 - r * uc;
  const mjtNum rd = a[6] * f0 + a[7] * f1 + a[8] * f2;
  // d/dt (R(psi) [u, v], r)  (mjship.core.planar.planar_qacc)
  const mjtNum qacc[3] = {c * ud - s * vd - r * yd, s * ud + c * vd + r * xd, rd};

  const mjtNum force[2] = {tp, ts};
  hull_set_passive(m, d, 3, h->dadr, qacc, 2, h->act, force);
}

PLUGIN_LIB_INIT(mjship_otter_hull) {
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = NAME;
  plugin.capabilityflags |= mjPLUGIN_PASSIVE;
  plugin.nattribute = NATTR;
  plugin.attributes = kAttributes;
  plugin.nstate = otter_nstate;
  plugin.init = otter_init;
  plugin.destroy = otter_destroy;
  plugin.copy = otter_copy;
  plugin.reset = otter_reset;
  plugin.compute = otter_compute;
  mjp_registerPlugin(&plugin);
}
