/* The introspection API (symgen.h): build info, names, the mode table, field tables;
 * the joint-table field table that replaced the legacy size query. */
#include "test_util.h"

/* A field table: the names in order, fields ascending and not overlapping, inside the struct. */
static void check_field_table(const symgen_field_t *f, int32_t count, const char *const *names, size_t size)
{
    size_t end = 0;
    int32_t i;
    for (i = 0; i < count; ++i) {
        size_t esz = (f[i].type == SYMGEN_FIELD_REAL) ? sizeof(symgen_real)
            : ((f[i].type == SYMGEN_FIELD_INT32) ? sizeof(int32_t)
               : ((f[i].type == SYMGEN_FIELD_PTR_REAL) ? sizeof(const symgen_real *) : sizeof(int)));
        CHECK(strcmp(f[i].name, names[i]) == 0);
        CHECK((f[i].type >= SYMGEN_FIELD_REAL) && (f[i].type <= SYMGEN_FIELD_PTR_REAL) && (f[i].count >= 1));
        /* every element aligned for its type */
        CHECK(((size_t)f[i].offset % esz) == 0 || f[i].type == SYMGEN_FIELD_INT);
        CHECK((size_t)f[i].offset >= end);
        end = (size_t)f[i].offset + esz * (size_t)f[i].count;
    }
    CHECK(end <= size);
}

/* the config enumerations and their names: valid values are 1..count, in this order */
typedef struct {
    symgen_status_t (*fn)(int32_t value, const char **name);
    int32_t count;
    int32_t values[3];
    const char *names[3];
} option_names_t;

static const option_names_t OPTIONS[] = {
    {symgen_damping_name, 3, {SYMGEN_DAMPING_CONSTANT, SYMGEN_DAMPING_ADAPTIVE, SYMGEN_DAMPING_NONE},
     {"constant", "adaptive", "none"}},
    {symgen_integrator_name, 2, {SYMGEN_INTEGRATOR_EULER, SYMGEN_INTEGRATOR_RK4, 0}, {"euler", "rk4", NULL}},
};

void test_abi(void)
{
    symgen_build_info_t bi;
    symgen_mode_info_t mi;
    const symgen_field_t *f = NULL;
    const char *name = NULL;
    int32_t count = -1;
    int32_t i;
    int32_t k;
    /* the scratch area is the last member (only padding after it), real-aligned and a whole
     * number of reals: init zeroes it and the trailing padding as one byte range */
    CHECK(offsetof(symgen_planner_t, scratch) + sizeof(symgen_planner_scratch_t) <= sizeof(symgen_planner_t));
    CHECK(sizeof(symgen_planner_t) - (offsetof(symgen_planner_t, scratch) + sizeof(symgen_planner_scratch_t))
          < sizeof(void *));
    CHECK(offsetof(symgen_planner_t, scratch) % sizeof(symgen_real) == 0);
    CHECK(sizeof(symgen_planner_scratch_t) % sizeof(symgen_real) == 0);

    /* build info */
    CHECK_ST(symgen_build_info(NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_build_info(&bi), SYMGEN_OK);
    CHECK(bi.sizeof_real == (int32_t)sizeof(symgen_real));
    CHECK(bi.max_n == SYMGEN_MAX_N);
    CHECK(bi.max_m == SYMGEN_MAX_M);
    CHECK(bi.max_ee == SYMGEN_MAX_EE);
    CHECK(bi.sizeof_planner == (int32_t)sizeof(symgen_planner_t));
    CHECK(bi.alignof_planner >= (int32_t)sizeof(symgen_real) || bi.alignof_planner >= (int32_t)sizeof(void *));
    CHECK((bi.sizeof_planner % bi.alignof_planner) == 0);
    CHECK(bi.sizeof_config == (int32_t)sizeof(symgen_config_t));
    CHECK(bi.sizeof_step_info == (int32_t)sizeof(symgen_step_info_t));
    CHECK(bi.sizeof_playback == (int32_t)sizeof(symgen_playback_t));
    CHECK(bi.sizeof_terms == (int32_t)sizeof(symgen_terms_t));
    CHECK(bi.sizeof_model == (int32_t)sizeof(symgen_model_t));
    CHECK(bi.sizeof_joint_table == (int32_t)sizeof(symgen_joint_table_t));
    CHECK(bi.alignof_joint_table >= (int32_t)sizeof(int32_t));
    CHECK(bi.alignof_joint_table <= bi.alignof_planner); /* the binding's buffers are planner-aligned */
    CHECK((bi.sizeof_joint_table % bi.alignof_joint_table) == 0);
    CHECK_ST(symgen_build_matches(), SYMGEN_OK);
    CHECK(SYMGEN_ABI == SYMGEN_MAX_N + 100 * SYMGEN_MAX_M + 10000 * SYMGEN_MAX_EE + 100000 * (int32_t)sizeof(symgen_real));

    /* symgen_finite */
    {
        symgen_real x[3] = {SYMGEN_R(1.0), SYMGEN_R(-2.0), SYMGEN_R(0.0)};
        volatile symgen_real zero = SYMGEN_R(0.0);
        CHECK_ST(symgen_finite(3, x), SYMGEN_OK);
        CHECK_ST(symgen_finite(0, NULL), SYMGEN_OK);
        CHECK_ST(symgen_finite(1, NULL), SYMGEN_ERR_NULL);
        CHECK_ST(symgen_finite(-1, x), SYMGEN_ERR_RANGE);
        x[1] = SYMGEN_R(1.0) / zero;
        CHECK_ST(symgen_finite(3, x), SYMGEN_ERR_NONFINITE);
        CHECK_ST(symgen_finite(1, x), SYMGEN_OK);   /* only the first n */
        x[1] = zero / zero;
        CHECK_ST(symgen_finite(3, x), SYMGEN_ERR_NONFINITE);
    }

    /* status names */
    CHECK(strcmp(symgen_status_name(SYMGEN_OK), "SYMGEN_OK") == 0);
    CHECK(strcmp(symgen_status_name(SYMGEN_ERR_NULL), "SYMGEN_ERR_NULL") == 0);
    CHECK(strcmp(symgen_status_name(SYMGEN_ERR_FACTOR), "SYMGEN_ERR_FACTOR") == 0);
    CHECK(strcmp(symgen_status_name(SYMGEN_ERR_DONE), "SYMGEN_ERR_DONE") == 0);
    CHECK(strcmp(symgen_status_name((symgen_status_t)1), "SYMGEN_STATUS_UNKNOWN") == 0);
    CHECK(strcmp(symgen_status_name((symgen_status_t)-11), "SYMGEN_STATUS_UNKNOWN") == 0);

    /* option names: each function rejects NULL and the values just outside its range */
    for (i = 0; i < (int32_t)(sizeof OPTIONS / sizeof OPTIONS[0]); ++i) {
        const option_names_t *o = &OPTIONS[i];
        int32_t v;
        CHECK_ST(o->fn(1, NULL), SYMGEN_ERR_NULL);
        CHECK_ST(o->fn(0, &name), SYMGEN_ERR_MODE);
        CHECK_ST(o->fn(o->count + 1, &name), SYMGEN_ERR_MODE);
        for (v = 0; v < o->count; ++v) {
            CHECK(o->values[v] == v + 1);
            CHECK_ST(o->fn(o->values[v], &name), SYMGEN_OK);
            CHECK(strcmp(name, o->names[v]) == 0);
        }
    }

    /* the mode table: the five paper modes first, then the three two-end-effector modes,
     * m from the rows (rows with m > SYMGEN_MAX_M are listed; init refuses them) */
    CHECK_ST(symgen_mode_count(NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_mode_count(&count), SYMGEN_OK);
#ifdef SYMGEN_TEST_MODES
    CHECK(count == 9);
#else
    CHECK(count == 8);
#endif
    CHECK_ST(symgen_mode_info(0, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_mode_info(-1, &mi), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_mode_info(count, &mi), SYMGEN_ERR_RANGE);
    for (i = 0; i < count; ++i) {
        int32_t m;
        int32_t e;
        CHECK_ST(symgen_mode_info(i, &mi), SYMGEN_OK);
        m = (mi.base != SYMGEN_BASE_FREE) ? 3 : 0;
        for (e = 0; e < 8; ++e) {
            m += (((mi.ee_tasks & SYMGEN_TASK_EE(e, SYMGEN_TASK_EE_POSITION)) != 0) ? 3 : 0)
                + (((mi.ee_tasks & SYMGEN_TASK_EE(e, SYMGEN_TASK_EE_ORIENTATION)) != 0) ? 3 : 0);
        }
        CHECK(mi.m == m);
        CHECK((mi.m >= 1) && (mi.m <= 16));
        CHECK(mi.name != NULL);
        for (k = 0; k < i; ++k) {
            symgen_mode_info_t other;
            CHECK_ST(symgen_mode_info(k, &other), SYMGEN_OK);
            CHECK(other.id != mi.id);
        }
    }
    {
        static const struct {
            int32_t id;
            const char *name;
            int32_t tasks;
            int32_t base;
        } paper[5] = {
            { SYMGEN_MODE_POSE, "pose", SYMGEN_TASK_EE_POSITION | SYMGEN_TASK_EE_ORIENTATION, SYMGEN_BASE_FREE },
            { SYMGEN_MODE_POSITION, "position", SYMGEN_TASK_EE_POSITION, SYMGEN_BASE_HELD },
            { SYMGEN_MODE_ORIENTATION, "orientation", SYMGEN_TASK_EE_ORIENTATION, SYMGEN_BASE_HELD },
            { SYMGEN_MODE_POSITION_BASE, "position_base", SYMGEN_TASK_EE_POSITION, SYMGEN_BASE_STEERED },
            { SYMGEN_MODE_ORIENTATION_BASE, "orientation_base", SYMGEN_TASK_EE_ORIENTATION, SYMGEN_BASE_STEERED },
        };
        for (i = 0; i < 5; ++i) {
            CHECK_ST(symgen_mode_info(i, &mi), SYMGEN_OK);
            CHECK(mi.id == paper[i].id);
            CHECK(strcmp(mi.name, paper[i].name) == 0);
            CHECK(mi.ee_tasks == paper[i].tasks);
            CHECK(mi.base == paper[i].base);
            CHECK(mi.m == 6);
        }
    }
    {
        static const struct {
            int32_t id;
            const char *name;
            int32_t tasks;
            int32_t base;
            int32_t m;
        } dual[3] = {
            { SYMGEN_MODE_POSE_BALANCE, "pose_balance", 3, SYMGEN_BASE_HELD, 9 },
            { SYMGEN_MODE_DUAL_POSE, "dual_pose", 15, SYMGEN_BASE_FREE, 12 },
            { SYMGEN_MODE_DUAL_POSE_HELD, "dual_pose_held", 15, SYMGEN_BASE_HELD, 15 },
        };
        for (i = 0; i < 3; ++i) {
            CHECK_ST(symgen_mode_info(5 + i, &mi), SYMGEN_OK);
            CHECK(mi.id == dual[i].id);
            CHECK(strcmp(mi.name, dual[i].name) == 0);
            CHECK(mi.ee_tasks == dual[i].tasks);
            CHECK(mi.base == dual[i].base);
            CHECK(mi.m == dual[i].m);
        }
    }

    /* field tables */
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_CONFIG, NULL, &count), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_CONFIG, &f, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_struct_fields(0, &f, &count), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_struct_fields(4, &f, &count), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_struct_fields(-1, &f, &count), SYMGEN_ERR_RANGE);
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_CONFIG, &f, &count), SYMGEN_OK);
    CHECK(count == 13);
    if (count == 13) {
        static const char *const names[13] = { "mode", "damping", "integrator", "dt", "t_f", "t_s",
                                               "lambda", "epsilon", "lambda_max", "feedback_gain",
                                               "p_target", "R_target", "quat_base_target" };
        check_field_table(f, count, names, sizeof(symgen_config_t));
        CHECK(f[0].offset == (int32_t)offsetof(symgen_config_t, mode) && f[0].type == SYMGEN_FIELD_INT);
        CHECK(f[3].offset == (int32_t)offsetof(symgen_config_t, dt) && f[3].type == SYMGEN_FIELD_REAL);
        CHECK(f[10].offset == (int32_t)offsetof(symgen_config_t, p_target) && f[10].count == 3 * SYMGEN_MAX_EE);
        CHECK(f[11].offset == (int32_t)offsetof(symgen_config_t, R_target) && f[11].count == 9 * SYMGEN_MAX_EE);
        CHECK(f[12].offset == (int32_t)offsetof(symgen_config_t, quat_base_target) && f[12].count == 4);
    }
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_STEP_INFO, &f, &count), SYMGEN_OK);
    CHECK(count == 13);
    if (count == 13) {
        static const char *const names[13] = { "k", "singular_region", "least_squares", "t", "qdot", "b",
                                               "Aqdot", "lambda", "sigma", "p_e", "R_e", "p_d", "R_d" };
        check_field_table(f, count, names, sizeof(symgen_step_info_t));
        CHECK(f[0].type == SYMGEN_FIELD_INT32 && f[1].type == SYMGEN_FIELD_INT32 && f[2].type == SYMGEN_FIELD_INT32);
        CHECK(f[4].count == SYMGEN_MAX_N && f[5].count == SYMGEN_MAX_M && f[6].count == SYMGEN_MAX_M);
        CHECK(f[5].offset == (int32_t)offsetof(symgen_step_info_t, b));
        CHECK(f[9].offset == (int32_t)offsetof(symgen_step_info_t, p_e) && f[9].count == 3 * SYMGEN_MAX_EE);
        CHECK(f[12].offset == (int32_t)offsetof(symgen_step_info_t, R_d) && f[12].count == 9 * SYMGEN_MAX_EE);
    }
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_JOINT_TABLE, &f, NULL), SYMGEN_ERR_NULL);
    CHECK_ST(symgen_struct_fields(SYMGEN_STRUCT_JOINT_TABLE, &f, &count), SYMGEN_OK);
    CHECK(count == 5);
    if (count == 5) {
        static const char *const names[5] = { "n", "num_knots", "t", "theta", "qdot" };
        static const symgen_real kt[2] = { 0, 1 };
        static const symgen_real kth[4] = { 0, 0, 1, 1 };
        static const symgen_real kqd[4] = { 0, 0, 0, 0 };
        symgen_real out_th[2] = { -1, -1 };
        union { symgen_joint_table_t table; unsigned char bytes[sizeof(symgen_joint_table_t)]; } buf;
        const symgen_real *p;
        check_field_table(f, count, names, sizeof(symgen_joint_table_t));
        CHECK(f[0].offset == (int32_t)offsetof(symgen_joint_table_t, n) && f[0].type == SYMGEN_FIELD_INT32);
        CHECK(f[1].offset == (int32_t)offsetof(symgen_joint_table_t, num_knots) && f[1].type == SYMGEN_FIELD_INT32);
        CHECK(f[2].offset == (int32_t)offsetof(symgen_joint_table_t, t) && f[2].type == SYMGEN_FIELD_PTR_REAL);
        CHECK(f[3].offset == (int32_t)offsetof(symgen_joint_table_t, theta) && f[3].type == SYMGEN_FIELD_PTR_REAL);
        CHECK(f[4].offset == (int32_t)offsetof(symgen_joint_table_t, qdot) && f[4].type == SYMGEN_FIELD_PTR_REAL);
        for (i = 0; i < 5; ++i) {
            CHECK(f[i].count == 1);
        }
        /* a table filled byte-wise through the field table, as a binding does, is the table */
        memset(buf.bytes, 0, sizeof buf.bytes);
        count = 2;
        memcpy(buf.bytes + f[0].offset, &count, sizeof count);
        memcpy(buf.bytes + f[1].offset, &count, sizeof count);
        p = kt;
        memcpy(buf.bytes + f[2].offset, &p, sizeof p);
        p = kth;
        memcpy(buf.bytes + f[3].offset, &p, sizeof p);
        p = kqd;
        memcpy(buf.bytes + f[4].offset, &p, sizeof p);
        CHECK(buf.table.n == 2 && buf.table.num_knots == 2);
        CHECK(buf.table.t == kt && buf.table.theta == kth && buf.table.qdot == kqd);
        CHECK_ST(symgen_joint_table_eval(&buf.table, (symgen_real)0.5, out_th, NULL), SYMGEN_OK);
        CHECK(fabs((double)out_th[0] - 0.5) < 1e-6 && fabs((double)out_th[1] - 0.5) < 1e-6);
    }
}
