/* options.h -- the scene options' table (options.c), for the library. */
#ifndef DURER_OPTIONS_H
#define DURER_OPTIONS_H

#include "durer.h"

/* How many values an option has (0 for an unknown option). */
int dr_option_value_count(durer_option option);
/* An option's name in messages ("sphere method"); NULL for an unknown one. */
const char *dr_option_label(durer_option option);

#endif
