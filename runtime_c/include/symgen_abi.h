/* Layout introspection for language bindings (symgen/cplanner.py): the sizes of the
 * public structs as this build of the runtime sees them, so a binding can check that its
 * mirror of the structs matches (precision, SYMGEN_MAX_N, padding).
 * These are constant queries that cannot fail, hence the size_t returns. */
#ifndef SYMGEN_ABI_H
#define SYMGEN_ABI_H

#include <stddef.h>

size_t symgen_sizeof_real(void);        /* 4 (float build) or 8 */
size_t symgen_max_n(void);              /* SYMGEN_MAX_N */
size_t symgen_sizeof_terms(void);       /* symgen_terms_t */
size_t symgen_sizeof_model(void);       /* symgen_model_t */
size_t symgen_sizeof_config(void);      /* symgen_config_t */
size_t symgen_sizeof_planner(void);     /* symgen_planner_t */
size_t symgen_sizeof_planner_scratch(void); /* symgen_planner_scratch_t: the last member of
                                               symgen_planner_t, a multiple of the real size
                                               (a binding may mirror it as an array of reals) */
size_t symgen_sizeof_step_info(void);   /* symgen_step_info_t */
size_t symgen_sizeof_dls_options(void); /* symgen_dls_options_t */
size_t symgen_sizeof_dls_report(void);  /* symgen_dls_report_t */

#endif /* SYMGEN_ABI_H */
