/*
 * thesis-variable.c - abs.mode = variable as a plugin: the thesis' phase
 * logic of thesis-fixed.c with the improved rear slip threshold of
 * doc/model.md 8 (from the lateral-yaw damping ratio of the truth record;
 * needs abs.plugin_truth = on).
 *
 *   cc -shared -fPIC -O2 -Iinclude -o thesis-variable.so examples/controllers/thesis-variable.c
 */
#define THESIS_VARIABLE 1
#include "thesis-fixed.c"
