/* cmocka.h for the cross builds: the shim (see ../cmocka_shim.h). */
#include "../cmocka_shim.h"
