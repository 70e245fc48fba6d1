/* Introspection for bindings (symgen.h "introspection"): status and option names, build
 * parameters, the field tables of the public structs and the mode (task) table, which the
 * planner step also reads (symgen_i_mode). */
#include "internal.h"

/* ---- the mode (task) table: one row per mode ---- */

/* m from the row's tasks: 3 rows per end-effector task bit (two bits per end effector,
 * up to 4 end effectors in a row), 3 momentum rows unless the base is free. */
#define MODE_BIT(tasks, b) ((((tasks) >> (b)) & 1) != 0 ? 3 : 0)
#define MODE_M(tasks, base)                                                                \
    (MODE_BIT(tasks, 0) + MODE_BIT(tasks, 1) + MODE_BIT(tasks, 2) + MODE_BIT(tasks, 3)     \
     + MODE_BIT(tasks, 4) + MODE_BIT(tasks, 5) + MODE_BIT(tasks, 6) + MODE_BIT(tasks, 7)   \
     + (((base) != SYMGEN_BASE_FREE) ? 3 : 0))
#define MODE_ROW(id, name, tasks, base) { (id), (name), (tasks), (base), MODE_M((tasks), (base)) }

#define EE_POS SYMGEN_TASK_EE_POSITION
#define EE_ORI SYMGEN_TASK_EE_ORIENTATION
/* both tasks of end effector e */
#define EE_POSE(e) SYMGEN_TASK_EE((e), EE_POS | EE_ORI)

static const symgen_mode_info_t MODES[] = {
    MODE_ROW(SYMGEN_MODE_POSE, "pose", EE_POS | EE_ORI, SYMGEN_BASE_FREE),
    MODE_ROW(SYMGEN_MODE_POSITION, "position", EE_POS, SYMGEN_BASE_HELD),
    MODE_ROW(SYMGEN_MODE_ORIENTATION, "orientation", EE_ORI, SYMGEN_BASE_HELD),
    MODE_ROW(SYMGEN_MODE_POSITION_BASE, "position_base", EE_POS, SYMGEN_BASE_STEERED),
    MODE_ROW(SYMGEN_MODE_ORIENTATION_BASE, "orientation_base", EE_ORI, SYMGEN_BASE_STEERED),
    /* two end effectors: the first tracks its pose, every joint keeps the base attitude (the
     * second arm balances); both poses with the base free; both poses with the base held */
    MODE_ROW(SYMGEN_MODE_POSE_BALANCE, "pose_balance", EE_POSE(0), SYMGEN_BASE_HELD),
    MODE_ROW(SYMGEN_MODE_DUAL_POSE, "dual_pose", EE_POSE(0) | EE_POSE(1), SYMGEN_BASE_FREE),
    MODE_ROW(SYMGEN_MODE_DUAL_POSE_HELD, "dual_pose_held", EE_POSE(0) | EE_POSE(1), SYMGEN_BASE_HELD),
#ifdef SYMGEN_TEST_MODES
    /* test-only: the end-effector position alone with a free base: m = 3 */
    MODE_ROW(6, "position_free", EE_POS, SYMGEN_BASE_FREE),
#endif
};

#define MODE_COUNT ((int32_t)(sizeof MODES / sizeof MODES[0]))

const symgen_mode_info_t *symgen_i_mode(int mode)
{
    int32_t i;
    for (i = 0; i < MODE_COUNT; ++i) {
        if (MODES[i].id == (int32_t)mode) {
            return &MODES[i];
        }
    }
    return NULL;
}

symgen_status_t symgen_mode_count(int32_t *count)
{
    if (count == NULL) {
        return SYMGEN_ERR_NULL;
    }
    *count = MODE_COUNT;
    return SYMGEN_OK;
}

symgen_status_t symgen_mode_info(int32_t index, symgen_mode_info_t *info)
{
    if (info == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if ((index < 0) || (index >= MODE_COUNT)) {
        return SYMGEN_ERR_RANGE;
    }
    *info = MODES[index];
    return SYMGEN_OK;
}

/* ---- names ---- */

const char *symgen_status_name(symgen_status_t status)
{
    static const char *const names[] = {
        "SYMGEN_OK",
        "SYMGEN_ERR_NULL",
        "SYMGEN_ERR_NONFINITE",
        "SYMGEN_ERR_RANGE",
        "SYMGEN_ERR_MODE",
        "SYMGEN_ERR_SINGULAR",
        "SYMGEN_ERR_FACTOR",
        "SYMGEN_ERR_RATE_LIMIT",
        "SYMGEN_ERR_JOINT_LIMIT",
        "SYMGEN_ERR_MODEL",
        "SYMGEN_ERR_DONE",
    };
    const int code = (int)status;
    if ((code > 0) || (code < (int)SYMGEN_ERR_DONE)) {
        return "SYMGEN_STATUS_UNKNOWN";
    }
    return names[-code];
}

symgen_status_t symgen_damping_name(int32_t damping, const char **name)
{
    static const char *const names[] = { "constant", "adaptive", "none" };
    if (name == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if ((damping < SYMGEN_DAMPING_CONSTANT) || (damping > SYMGEN_DAMPING_NONE)) {
        return SYMGEN_ERR_MODE;
    }
    *name = names[damping - SYMGEN_DAMPING_CONSTANT];
    return SYMGEN_OK;
}

symgen_status_t symgen_integrator_name(int32_t integrator, const char **name)
{
    static const char *const names[] = { "euler", "rk4" };
    if (name == NULL) {
        return SYMGEN_ERR_NULL;
    }
    if ((integrator < SYMGEN_INTEGRATOR_EULER) || (integrator > SYMGEN_INTEGRATOR_RK4)) {
        return SYMGEN_ERR_MODE;
    }
    *name = names[integrator - SYMGEN_INTEGRATOR_EULER];
    return SYMGEN_OK;
}

/* ---- build parameters ---- */

/* The alignment of a planner: the offset of one after a char. */
typedef struct {
    char c;              /* cppcheck-suppress unusedStructMember ; (read by offsetof only) */
    symgen_planner_t x;  /* cppcheck-suppress unusedStructMember */
} planner_align_t;

/* The alignment of a joint table, the same way. */
typedef struct {
    char c;                  /* cppcheck-suppress unusedStructMember ; (read by offsetof only) */
    symgen_joint_table_t x;  /* cppcheck-suppress unusedStructMember */
} joint_table_align_t;

symgen_status_t symgen_build_info(symgen_build_info_t *info)
{
    if (info == NULL) {
        return SYMGEN_ERR_NULL;
    }
    info->sizeof_real = (int32_t)sizeof(symgen_real);
    info->max_n = (int32_t)SYMGEN_MAX_N;
    info->max_m = (int32_t)SYMGEN_MAX_M;
    info->sizeof_planner = (int32_t)sizeof(symgen_planner_t);
    info->alignof_planner = (int32_t)offsetof(planner_align_t, x);
    info->sizeof_config = (int32_t)sizeof(symgen_config_t);
    info->sizeof_step_info = (int32_t)sizeof(symgen_step_info_t);
    info->sizeof_playback = (int32_t)sizeof(symgen_playback_t);
    info->sizeof_terms = (int32_t)sizeof(symgen_terms_t);
    info->sizeof_model = (int32_t)sizeof(symgen_model_t);
    info->sizeof_joint_table = (int32_t)sizeof(symgen_joint_table_t);
    info->alignof_joint_table = (int32_t)offsetof(joint_table_align_t, x);
    info->max_ee = (int32_t)SYMGEN_MAX_EE;
    return SYMGEN_OK;
}

/* ---- field tables ---- */

#define FIELD(S, f, type, count) { #f, (int32_t)offsetof(S, f), (type), (count) }
#define R SYMGEN_FIELD_REAL

static const symgen_field_t CONFIG_FIELDS[] = {
    FIELD(symgen_config_t, mode, SYMGEN_FIELD_INT, 1),
    FIELD(symgen_config_t, damping, SYMGEN_FIELD_INT, 1),
    FIELD(symgen_config_t, integrator, SYMGEN_FIELD_INT, 1),
    FIELD(symgen_config_t, dt, R, 1),
    FIELD(symgen_config_t, t_f, R, 1),
    FIELD(symgen_config_t, t_s, R, 1),
    FIELD(symgen_config_t, lambda, R, 1),
    FIELD(symgen_config_t, epsilon, R, 1),
    FIELD(symgen_config_t, lambda_max, R, 1),
    FIELD(symgen_config_t, feedback_gain, R, 1),
    FIELD(symgen_config_t, p_target, R, 3 * SYMGEN_MAX_EE),
    FIELD(symgen_config_t, R_target, R, 9 * SYMGEN_MAX_EE),
    FIELD(symgen_config_t, quat_base_target, R, 4),
};

static const symgen_field_t STEP_INFO_FIELDS[] = {
    FIELD(symgen_step_info_t, k, SYMGEN_FIELD_INT32, 1),
    FIELD(symgen_step_info_t, singular_region, SYMGEN_FIELD_INT32, 1),
    FIELD(symgen_step_info_t, least_squares, SYMGEN_FIELD_INT32, 1),
    FIELD(symgen_step_info_t, t, R, 1),
    FIELD(symgen_step_info_t, qdot, R, SYMGEN_MAX_N),
    FIELD(symgen_step_info_t, b, R, SYMGEN_MAX_M),
    FIELD(symgen_step_info_t, Aqdot, R, SYMGEN_MAX_M),
    FIELD(symgen_step_info_t, lambda, R, 1),
    FIELD(symgen_step_info_t, sigma, R, 1),
    FIELD(symgen_step_info_t, p_e, R, 3 * SYMGEN_MAX_EE),
    FIELD(symgen_step_info_t, R_e, R, 9 * SYMGEN_MAX_EE),
    FIELD(symgen_step_info_t, p_d, R, 3 * SYMGEN_MAX_EE),
    FIELD(symgen_step_info_t, R_d, R, 9 * SYMGEN_MAX_EE),
};

static const symgen_field_t JOINT_TABLE_FIELDS[] = {
    FIELD(symgen_joint_table_t, n, SYMGEN_FIELD_INT32, 1),
    FIELD(symgen_joint_table_t, num_knots, SYMGEN_FIELD_INT32, 1),
    FIELD(symgen_joint_table_t, t, SYMGEN_FIELD_PTR_REAL, 1),
    FIELD(symgen_joint_table_t, theta, SYMGEN_FIELD_PTR_REAL, 1),
    FIELD(symgen_joint_table_t, qdot, SYMGEN_FIELD_PTR_REAL, 1),
};

symgen_status_t symgen_struct_fields(int32_t which, const symgen_field_t **fields, int32_t *count)
{
    if ((fields == NULL) || (count == NULL)) {
        return SYMGEN_ERR_NULL;
    }
    if (which == SYMGEN_STRUCT_CONFIG) {
        *fields = CONFIG_FIELDS;
        *count = (int32_t)(sizeof CONFIG_FIELDS / sizeof CONFIG_FIELDS[0]);
    } else if (which == SYMGEN_STRUCT_STEP_INFO) {
        *fields = STEP_INFO_FIELDS;
        *count = (int32_t)(sizeof STEP_INFO_FIELDS / sizeof STEP_INFO_FIELDS[0]);
    } else if (which == SYMGEN_STRUCT_JOINT_TABLE) {
        *fields = JOINT_TABLE_FIELDS;
        *count = (int32_t)(sizeof JOINT_TABLE_FIELDS / sizeof JOINT_TABLE_FIELDS[0]);
    } else {
        return SYMGEN_ERR_RANGE;
    }
    return SYMGEN_OK;
}
