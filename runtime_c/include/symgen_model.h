#include "symgen.h" /* compatibility shim: symgen.h is the one public header (CHANGELOG.md) */
