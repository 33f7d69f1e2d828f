/* replay.c -- the regression corpus (tests/regress/TARGET/) without
 * libFuzzer: a main that feeds each file named on the command line to a
 * fuzz target's LLVMFuzzerTestOneInput, as fuzz/run's replay does.  A
 * target's check that fails aborts (fuzz/fuzz.h), which is the verdict.
 * `make mutants` links one per target against the plain library, so a
 * mutant is judged by the corpus without a sanitizer build of its own. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
    int i, passed = 0;
    for (i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        uint8_t *data;
        long size;
        if (!f || fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
            fprintf(stderr, "replay: cannot read %s\n", argv[i]);
            return 1;
        }
        data = malloc(size > 0 ? (size_t)size : 1);
        if (!data || fread(data, 1, (size_t)size, f) != (size_t)size) {
            fprintf(stderr, "replay: cannot read %s\n", argv[i]);
            return 1;
        }
        fclose(f);
        LLVMFuzzerTestOneInput(data, (size_t)size);
        free(data);
        passed++;
    }
    printf("replay: %d passed, 0 failed\n", passed);
    return 0;
}
