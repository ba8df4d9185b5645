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
#define PLUGIN_LIB_INIT mjPLUGIN_LIB_INIT(mjship_planar_hull)
#else
#define ACTUATOR_CTRL(m, a) (a)
#define ACTUATOR_ROW(m, a) (a)
#define PLUGIN_LIB_INIT mjPLUGIN_LIB_INIT
#endif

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

static int read_number(const mjModel* m, int instance, const char* key, int required, mjtNum* out) {
  const char* text = mj_getPluginConfig(m, instance, key);
  if (!text || !text[0]) {
    if (required) {
      mju_warning("mjship.planar_hull: config '%s' is required", key);
      return -1;
    }
    *out = 0;
    return 0;
  }
  char* end = NULL;
  double value = strtod(text, &end);
  if (end == text || !isfinite(value) || value < 0) {
    mju_warning("mjship.planar_hull: config '%s' must be a finite non-negative number, got '%s'",
                key, text);
    return -1;
  }
  *out = value;
  return 0;
}

static int find_actuators(const mjModel* m, int instance, int act[2]) {
  const char* text = mj_getPluginConfig(m, instance, "actuators");
  char names[2][256];
  if (!text || sscanf(text, "%255s %255s", names[0], names[1]) != 2) {
    mju_warning("mjship.planar_hull: config 'actuators' must name the surge and yaw actuators");
    return -1;
  }
  for (int k = 0; k < 2; k++) {
    int a = mj_name2id(m, mjOBJ_ACTUATOR, names[k]);
    if (a < 0) {
      mju_warning("mjship.planar_hull: no actuator '%s'", names[k]);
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
      mju_warning("mjship.planar_hull: actuator '%s' must be a plain fixed-gain motor", names[k]);
      return -1;
    }
    act[k] = a;
  }
  return 0;
}

static int hull_init(const mjModel* m, mjData* d, int instance) {
  Hull* h = (Hull*)calloc(1, sizeof(Hull));
  if (!h) return -1;
  mjtNum* p[9] = {&h->m11, &h->m22, &h->m33, &h->d11, &h->d22, &h->d33,
                  &h->d11q, &h->d22q, &h->d33q};
  for (int k = 0; k < 9; k++) {
    if (read_number(m, instance, kAttributes[k], k < 6, p[k])) goto fail;
  }
  if (h->m11 <= 0 || h->m22 <= 0 || h->m33 <= 0) {
    mju_warning("mjship.planar_hull: m11, m22, m33 must be positive");
    goto fail;
  }
  h->body = -1;
  for (int b = 0; b < m->nbody; b++) {
    if (m->body_plugin[b] == instance) h->body = b;
  }
  if (h->body < 0 || m->body_jntnum[h->body] != 3) {
    mju_warning("mjship.planar_hull: attach the plugin to a body with joints x, y, yaw");
    goto fail;
  }
  static const int types[3] = {mjJNT_SLIDE, mjJNT_SLIDE, mjJNT_HINGE};
  for (int k = 0; k < 3; k++) {
    int j = m->body_jntadr[h->body] + k;
    const mjtNum* axis = m->jnt_axis + 3 * j;
    if (m->jnt_type[j] != types[k] || axis[k == 2 ? 2 : k] != 1 ||
        axis[0] + axis[1] + axis[2] != 1) {
      mju_warning("mjship.planar_hull: joints must be slide x, slide y, hinge z (unit axes)");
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

static void hull_destroy(mjData* d, int instance) {
  free((Hull*)d->plugin_data[instance]);
  d->plugin_data[instance] = 0;
}

static void hull_copy(mjData* dest, const mjModel* m, const mjData* src, int instance) {
  Hull* h = (Hull*)malloc(sizeof(Hull));
  memcpy(h, (const Hull*)src->plugin_data[instance], sizeof(Hull));
  dest->plugin_data[instance] = (uintptr_t)h;
}

static int hull_nstate(const mjModel* m, int instance) { return 2; }

static void hull_reset(const mjModel* m, mjtNum* plugin_state, void* plugin_data, int instance) {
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

static void hull_compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  if (!(capability_bit & mjPLUGIN_PASSIVE)) return;
  const Hull* h = (const Hull*)d->plugin_data[instance];
  int nv = m->nv;
  const mjtNum psi = d->qpos[h->qadr[2]];
  const mjtNum xd = d->qvel[h->dadr[0]], yd = d->qvel[h->dadr[1]], r = d->qvel[h->dadr[2]];
  const mjtNum c = cos(psi), s = sin(psi);
  const mjtNum u = c * xd + s * yd, v = -s * xd + c * yd;

  mjtNum force[2];
  for (int k = 0; k < 2; k++) force[k] = motor_force(m, d, h->act[k]);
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
  plugin.name = "mjship.planar_hull";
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
