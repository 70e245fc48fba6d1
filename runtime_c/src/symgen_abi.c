/* Layout introspection: see symgen_abi.h. */
#include "symgen_abi.h"

#include "symgen_config.h"
#include "symgen_dls.h"
#include "symgen_model.h"
#include "symgen_planner.h"

size_t symgen_sizeof_real(void)
{
    return sizeof(symgen_real);
}

size_t symgen_max_n(void)
{
    return (size_t)SYMGEN_MAX_N;
}

size_t symgen_sizeof_terms(void)
{
    return sizeof(symgen_terms_t);
}

size_t symgen_sizeof_model(void)
{
    return sizeof(symgen_model_t);
}

size_t symgen_sizeof_config(void)
{
    return sizeof(symgen_config_t);
}

size_t symgen_sizeof_planner(void)
{
    return sizeof(symgen_planner_t);
}

size_t symgen_sizeof_planner_scratch(void)
{
    return sizeof(symgen_planner_scratch_t);
}

size_t symgen_sizeof_step_info(void)
{
    return sizeof(symgen_step_info_t);
}

size_t symgen_sizeof_dls_options(void)
{
    return sizeof(symgen_dls_options_t);
}

size_t symgen_sizeof_dls_report(void)
{
    return sizeof(symgen_dls_report_t);
}
