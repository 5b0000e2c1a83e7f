/* Plan with chi from C: the k cheapest homotopy classes of a scene file.
 *
 *   cc -I crates/chi-ffi/include examples/c/plan.c -L target/release -lchi_ffi -o plan
 *   ./plan examples/scenes/linked_tori.json 10
 *
 * Prints one line per class: "class <rank> cost <cost> key <k0> <k1> ... points <n>".
 */
#include <stdio.h>
#include <stdlib.h>

#include "chi_plan.h"

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    if (text && fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        text = NULL;
    }
    if (text) text[n] = '\0';
    fclose(f);
    return text;
}

static int fail(chi_error *err) {
    fprintf(stderr, "chi error %d: %s\n", (int)chi_error_status(err), chi_error_message(err));
    chi_error_free(err);
    return 1;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s SCENE.json K\n", argv[0]);
        return 2;
    }
    char *scene = read_file(argv[1]);
    if (!scene) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 2;
    }
    chi_error *err = NULL;
    chi_planner *planner = chi_planner_new_from_json(scene, &err);
    free(scene);
    if (!planner) return fail(err);

    /* The scene's own start and goal for the 16³ example; any free points work. */
    double start[3] = {1.5, 1.5, 1.5}, goal[3] = {14.5, 14.5, 14.5};
    chi_query q = chi_query_default();
    q.k = (size_t)atoi(argv[2]);
    chi_result *result = NULL;
    if (chi_plan(planner, start, goal, &q, &result, &err) != CHI_STATUS_OK) {
        chi_planner_free(planner);
        return fail(err);
    }
    size_t m = chi_result_components(result), dim = chi_result_dim(result);
    for (size_t i = 0; i < chi_result_count(result); i++) {
        double cost;
        int64_t key[16];
        size_t len;
        if (m > 16 || chi_result_cost(result, i, &cost) != CHI_STATUS_OK ||
            chi_result_class_key(result, i, key, 16) != CHI_STATUS_OK ||
            chi_result_path_len(result, i, &len) != CHI_STATUS_OK) {
            fprintf(stderr, "accessor failed\n");
            return 1;
        }
        double *points = malloc(len * dim * sizeof(double));
        if (!points || chi_result_path_points(result, i, points, len * dim) != CHI_STATUS_OK) {
            fprintf(stderr, "path failed\n");
            return 1;
        }
        printf("class %zu cost %.17g key", i + 1, cost);
        for (size_t c = 0; c < m; c++) printf(" %lld", (long long)key[c]);
        printf(" points %zu from %g,%g,%g\n", len, points[0], points[1], points[2]);
        free(points);
    }
    printf("stop %s\n", chi_result_stop_reason(result));

    /* Errors, not crashes: a NULL planner, k = 0, and an index out of range. A failed call
     * sets its out-parameter to NULL. */
    chi_result *none = NULL;
    if (chi_plan(NULL, start, goal, &q, &none, &err) != CHI_STATUS_NULL_POINTER) return 1;
    printf("null planner: %s\n", chi_error_message(err));
    chi_error_free(err);
    q.k = 0;
    if (chi_plan(planner, start, goal, &q, &none, &err) != CHI_STATUS_INVALID_INPUT) return 1;
    printf("k = 0: %s\n", chi_error_message(err));
    chi_error_free(err);
    double cost;
    if (chi_result_cost(result, 1000, &cost) != CHI_STATUS_OUT_OF_RANGE) return 1;

    chi_result_free(result);
    chi_planner_free(planner);
    return 0;
}
