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

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

// MuJoCo 4 gave actuators their own ctrl and moment-row addresses and the plugin-library
// constructor a name; MuJoCo 3.x indexes both by the actuator and takes no name.
#if mjVERSION_HEADER >= 4000000
#define ACTUATOR_CTRL(m, a) ((m)->actuator_ctrladr[a])
#define ACTUATOR_ROW(m, a) ((m)->actuator_outadr[a])
#define PLUGIN_LIB_INIT mjPLUGIN_LIB_INIT(mjship_otter_hull)
#else
#define ACTUATOR_CTRL(m, a) (a)
#define ACTUATOR_ROW(m, a) (a)
#define PLUGIN_LIB_INIT mjPLUGIN_LIB_INIT
#endif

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

// Up to `most` finite numbers from config `key` into out; the count, or -1 (with a warning).
static int read_numbers(const mjModel* m, int instance, const char* key, mjtNum* out, int most) {
  const char* text = mj_getPluginConfig(m, instance, key);
  if (!text || !text[0]) {
    mju_warning(NAME ": config '%s' is required", key);
    return -1;
  }
  int n = 0;
  const char* p = text;
  for (;;) {
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == ',') p++;
    if (!*p) break;
    char* end = NULL;
    double value = strtod(p, &end);
    if (end == p || !isfinite(value) || n == most) {
      mju_warning(NAME ": config '%s' must be at most %d finite numbers, got '%s'", key, most, text);
      return -1;
    }
    out[n++] = value;
    p = end;
  }
  return n;
}

static int read_one(const mjModel* m, int instance, const char* key, int nonnegative, mjtNum* out) {
  if (read_numbers(m, instance, key, out, 1) != 1) {
    mju_warning(NAME ": config '%s' must be one number", key);
    return -1;
  }
  if (nonnegative && *out < 0) {
    mju_warning(NAME ": config '%s' must be non-negative", key);
    return -1;
  }
  return 0;
}

static int find_actuators(const mjModel* m, int instance, int act[2]) {
  const char* text = mj_getPluginConfig(m, instance, "actuators");
  char names[2][256];
  if (!text || sscanf(text, "%255s %255s", names[0], names[1]) != 2) {
    mju_warning(NAME ": config 'actuators' must name the port and starboard thrust actuators");
    return -1;
  }
  for (int k = 0; k < 2; k++) {
    int a = mj_name2id(m, mjOBJ_ACTUATOR, names[k]);
    if (a < 0) {
      mju_warning(NAME ": no actuator '%s'", names[k]);
      return -1;
    }
    // Only stateless, fixed-gain, unbiased, undelayed actuators: their force is formed here.
    int plain = m->actuator_dyntype[a] == mjDYN_NONE && m->actuator_gaintype[a] == mjGAIN_FIXED &&
                m->actuator_biastype[a] == mjBIAS_NONE;
#if mjVERSION_HEADER >= 4000000  // MuJoCo 4's actuators can also carry these (3.x has none of them)
    plain = plain && m->actuator_ctrlnum[a] == 1 && m->actuator_outnum[a] == 1 &&
            m->actuator_delay[a] == 0 && m->actuator_damping[a] == 0 && m->actuator_armature[a] == 0;
#endif
    if (!plain) {
      mju_warning(NAME ": actuator '%s' must be a plain fixed-gain motor", names[k]);
      return -1;
    }
    act[k] = a;
  }
  return 0;
}

static int otter_init(const mjModel* m, mjData* d, int instance) {
  Otter* h = (Otter*)calloc(1, sizeof(Otter));
  if (!h) return -1;
  if (read_numbers(m, instance, "minv", h->minv, 9) != 9) {
    mju_warning(NAME ": config 'minv' must be the 9 entries of the inverse mass matrix");
    goto fail;
  }
  const char* keys[11] = {"mass", "xg", "yg", "a11", "a22", "d11", "d22", "d33", "d33q", "cf", "arm"};
  mjtNum* p[11] = {&h->mass, &h->xg, &h->yg, &h->a11, &h->a22, &h->d11,
                   &h->d22,  &h->d33, &h->d33q, &h->cf, &h->arm};
  for (int k = 0; k < 11; k++) {
    if (read_one(m, instance, keys[k], k != 1 && k != 2, p[k])) goto fail;
  }
  h->nstrips = read_numbers(m, instance, "strips", h->strips, MAXSTRIPS);
  if (h->nstrips < 1) goto fail;
  h->body = -1;
  for (int b = 0; b < m->nbody; b++) {
    if (m->body_plugin[b] == instance) h->body = b;
  }
  if (h->body < 0 || m->body_jntnum[h->body] != 3) {
    mju_warning(NAME ": attach the plugin to a body with joints x, y, yaw");
    goto fail;
  }
  static const int types[3] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  for (int k = 0; k < 3; k++) {
    int j = m->body_jntadr[h->body] + k;
    const mjtNum* axis = m->jnt_axis + 3 * j;
    if (m->jnt_type[j] != types[k] || axis[k == 2 ? 2 : k] != 1 ||
        axis[0] + axis[1] + axis[2] != 1) {
      mju_warning(NAME ": joints must be slide x, slide y, hinge z (unit axes)");
      goto fail;
    }
    h->qadr[k] = m->jnt_qposadr[j];
    h->dadr[k] = m->jnt_dofadr[j];
  }
  if (find_actuators(m, instance, h->act)) goto fail;
  h->stateadr = m->plugin_stateadr[instance];
  d->plugin_data[instance] = (uintptr_t)h;
  return 0;
fail:
  free(h);
  return -1;
}

static void otter_destroy(mjData* d, int instance) {
  free((Otter*)d->plugin_data[instance]);
  d->plugin_data[instance] = 0;
}

static void otter_copy(mjData* dest, const mjModel* m, const mjData* src, int instance) {
  Otter* h = (Otter*)malloc(sizeof(Otter));
  memcpy(h, (const Otter*)src->plugin_data[instance], sizeof(Otter));
  dest->plugin_data[instance] = (uintptr_t)h;
}

static int otter_nstate(const mjModel* m, int instance) { return 2; }

static void otter_reset(const mjModel* m, mjtNum* plugin_state, void* plugin_data, int instance) {
  plugin_state[0] = plugin_state[1] = 0;  // no current
}

// Force of a plain motor: gain * ctrl, ctrl and force clamped as mj_fwdActuation does.
static mjtNum motor_force(const mjModel* m, const mjData* d, int a) {
  mjtNum ctrl = d->ctrl[ACTUATOR_CTRL(m, a)];
  if (m->actuator_ctrllimited[a] && !(m->opt.disableflags & mjDSBL_CLAMPCTRL)) {
    ctrl = mju_clip(ctrl, m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
  }
  mjtNum force = m->actuator_gainprm[mjNGAIN * a] * ctrl;
  if (m->actuator_forcelimited[a]) {
    force = mju_clip(force, m->actuator_forcerange[2 * a], m->actuator_forcerange[2 * a + 1]);
  }
  return force;
}

static void otter_compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  if (!(capability_bit & mjPLUGIN_PASSIVE)) return;
  const Otter* h = (const Otter*)d->plugin_data[instance];
  int nv = m->nv;
  const mjtNum psi = d->qpos[h->qadr[2]];
  const mjtNum xd = d->qvel[h->dadr[0]], yd = d->qvel[h->dadr[1]], r = d->qvel[h->dadr[2]];
  const mjtNum c = cos(psi), s = sin(psi);
  const mjtNum u = c * xd + s * yd, v = -s * xd + c * yd;

  const mjtNum tp = motor_force(m, d, h->act[0]), ts = motor_force(m, d, h->act[1]);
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

  mj_markStack(d);
  mjtNum* vec = mj_stackAllocNum(d, nv);
  mjtNum* mqacc = mj_stackAllocNum(d, nv);
  mjtNum* bias = mj_stackAllocNum(d, nv);
  mjtNum* known = mj_stackAllocNum(d, nv);  // qfrc_actuator + J' xfrc_applied
  mju_zero(vec, nv);
  mju_zero(known, nv);
  for (int k = 0; k < 3; k++) vec[h->dadr[k]] = qacc[k];
  mj_mulM(m, d, mqacc, vec);
  mj_rne(m, d, 0, bias);
  const mjtNum force[2] = {tp, ts};
  for (int k = 0; k < 2; k++) {
    int o = ACTUATOR_ROW(m, h->act[k]);
    int adr = d->moment_rowadr[o];
    for (int j = 0; j < d->moment_rownnz[o]; j++) {
      known[d->moment_colind[adr + j]] += d->actuator_moment[adr + j] * force[k];
    }
  }
  for (int b = 1; b < m->nbody; b++) {
    const mjtNum* x = d->xfrc_applied + 6 * b;
    if (x[0] || x[1] || x[2] || x[3] || x[4] || x[5]) {
      mj_applyFT(m, d, x, x + 3, d->xipos + 3 * b, b, known);
    }
  }
  for (int k = 0; k < 3; k++) {
    int i = h->dadr[k];
    d->qfrc_passive[i] = mqacc[i] + bias[i] - known[i] - d->qfrc_applied[i];
  }
  mj_freeStack(d);
}

PLUGIN_LIB_INIT {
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
