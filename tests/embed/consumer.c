/* consumer.c - a program that uses libtsbrdf through <tsbrdf.h> alone: it
 * prints rho (1/sr) of a preset at paper angles in degrees, exactly as
 * `tsbrdf eval [--material NAME] PSI THETA PHI` does. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tsbrdf.h>

static double angle(const char *text)
{
    char *end;
    double value = strtod(text, &end);

    if (end == text || *end != '\0') {
        fprintf(stderr, "consumer: not a number: '%s'\n", text);
        exit(2);
    }
    return value;
}

int main(int argc, char **argv)
{
    const char *name = TSB_DEFAULT_PRESET; /* "paper-al" */
    const tsb_preset *preset;
    tsb_material material;
    tsb_model model;
    double rho[TSB_CHANNELS];
    tsb_status st;

    if (argc == 6 && strcmp(argv[1], "--material") == 0) {
        name = argv[2];
        argc -= 2;
        argv += 2;
    }
    if (argc != 4) {
        fprintf(stderr, "usage: consumer [--material NAME] PSI THETA PHI\n");
        return 2;
    }
    preset = tsb_preset_find(name);
    if (preset == NULL) {
        fprintf(stderr, "consumer: no material '%s'\n", name);
        return 2;
    }
    st = tsb_preset_material(preset, &material);
    if (st == TSB_OK)
        st = tsb_model_init(&model, &material, TSB_PATH_VECTOR);
    if (st == TSB_OK)
        st = tsb_eval_deg(&model, angle(argv[1]), angle(argv[2]),
                          angle(argv[3]), rho);
    if (st != TSB_OK) {
        fprintf(stderr, "consumer: %s\n", tsb_strerror(st));
        return 1;
    }
    printf("%.17g %.17g %.17g\n", rho[0], rho[1], rho[2]);
    return 0;
}
