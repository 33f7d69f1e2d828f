/*
 * verify.h -- durer-verify: the same scene rendered by durer and by POV-Ray,
 * compared hit buffer by hit buffer (docs/verification.md).
 *
 * Pipeline, one scene at a time:
 *   durer side  (durer_side.c)  durer_render + durer_cast -> vf_image
 *   translate   (translate.c)   the committed scene, read through the public
 *                               introspection API, written as POV-Ray SDL
 *   structure   (structure.c)   the same scene as one structure, compared
 *               (reader.c)      with verify's own reading of the file's text
 *   POV-Ray     (povray.c)      one run, the passes as animation frames
 *   decode      (decode.c)      16-bit frames -> vf_image
 *   compare     (compare.c)     figures, per-pixel errors, edge probes
 *   report      (report.c)      index.html with images and heat-maps
 * Only lib/include/durer.h is used: verify/ is a client of the library
 * (and of libc, libm and libpng).
 */
#ifndef DURER_VERIFY_H
#define DURER_VERIFY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "durer.h"
#include "methods.h" /* cli/: --method KEY=VALUE, shared with the durer command */

/* ------------------------------------------------------------- passes */

/* The POV-Ray frames of one run, in frame_number order. Position and
 * normal each take a coarse pass and two fine passes (K and K^2).  The
 * normal passes see the normal turned toward the ray (POV-Ray's slope
 * pattern); the front pass (texture white, interior_texture black) says
 * which side the ray met, which turns it back to the geometric normal. */
typedef enum vf_pass {
    VF_PASS_ID = 0,
    VF_PASS_POSITION = 1, /* 1, 2, 3: coarse, fine K, fine K^2 */
    VF_PASS_NORMAL = 4,   /* 4, 5, 6 */
    VF_PASS_BEAUTY = 7,
    VF_PASS_FRONT = 8,
    VF_PASS_COUNT = 9
} vf_pass;
#define VF_FINE_LEVELS 3
#define VF_FINE_K 4096.0

/* Where the position passes put world coordinates: value (p - lo) / (hi - lo)
 * per axis, kept inside [0, 1) because pattern values wrap. */
typedef struct vf_encoding {
    double lo[3], hi[3];
} vf_encoding;

/* ------------------------------------------------------- hit buffers */

/* Which object a pixel shows; object == DURER_INVALID_ID on a miss.  leaf is
 * the CSG leaf for CSG objects, else DURER_INVALID_ID. */
typedef struct vf_ids {
    uint32_t object, instance, leaf;
} vf_ids;

/* One renderer's view of a scene, row-major from the top-left pixel. */
typedef struct vf_image {
    int width, height;
    vf_ids *ids;
    double *position; /* 3 per pixel, world */
    double *normal;   /* 3 per pixel, unit, geometric: not turned toward the ray
                         (outward for solids, the winding's side for triangles) */
    unsigned char *front; /* 1 where the ray meets the side the normal points to */
    double *depth;        /* distance along the unit camera ray */
    float *color;         /* 3 per pixel, linear, clamped to [0, 1] */
} vf_image;

int vf_image_alloc(vf_image *im, int width, int height);
void vf_image_free(vf_image *im);
int vf_ids_equal(vf_ids a, vf_ids b);

/* ------------------------------------------------------- durer side */

/* A scene and the view both renderers draw. */
typedef struct vf_view {
    const durer_scene *scene;
    durer_camera camera;
    int width, height;
    int shadows;
    /* The scene file as verify's own reader read it (structure.c), or NULL:
     * the translation then takes every object's numbers, transform and
     * material from it, and only the tree and the ids from the scene. */
    const struct vf_structure *file;
} vf_view;

/* Render the view with durer_render (colour, depth, normal, id, position)
 * plus durer_cast per pixel for the instance and CSG leaf. 0 or -1. */
int vf_durer_render(const vf_view *view, vf_image *out, char *err, size_t err_size);
/* What durer sees along the camera ray through image point (px, py): one
 * pixel of a vf_image (index 0 of `out`, which holds one pixel). */
int vf_durer_sample(const vf_view *view, double px, double py, vf_image *out);
/* The position range covering every hit of `im`, with a margin. */
void vf_encoding_from_hits(const vf_image *im, vf_encoding *enc);

/* ---------------------------------------------------------- translate */

/* What the translation could not reproduce exactly (lighting only: every
 * durer primitive has an exact POV-Ray counterpart). */
typedef struct vf_mapping {
    int lighting_exact;   /* 1 when the beauty image must match */
    int single_precision; /* 1 when a mesh went through mesh2 (floats) */
    char why[512];        /* reasons, "; "-separated, when not exact */
} vf_mapping;

/* Write the POV-Ray SDL of the view (all VF_PASS_COUNT passes, switched on
 * frame_number) to f.  0, or -1 with a message. */
int vf_translate(FILE *f, const vf_view *view, const vf_encoding *enc, vf_mapping *mapping, char *err, size_t err_size);

/* ---------------------------------------------------------- structure */

/* What a scene is, as both translations see it: durer's committed scene
 * through introspection (structure.c), and the scene file's text through
 * durer-verify's own reader of the course grammar (reader.c, written from
 * docs/scene-format.md apart from lib/src/parse).  One shape per object id;
 * every number in world terms of its statement. */
typedef struct vf_shape {
    uint32_t object;     /* the object id */
    int type;            /* durer_object_type */
    uint32_t material;   /* DURER_DEFAULT_MATERIAL before any MaterialIndex; unused for CSG */
    uint32_t csg_parent; /* the CSG object it is a child of, or DURER_INVALID_ID */
    int csg_op;          /* durer_csg_op, for CSG */
    double world[16];    /* the product of the transforms above it */
    double *v;           /* sphere c r; plane unit n, offset; box min max; triangle v0 v1 v2;
                            polygon and mesh vertices, 3 each */
    size_t count;        /* numbers in v */
    uint32_t *index;     /* mesh: 3 per triangle */
    size_t index_count;
} vf_shape;

typedef struct vf_material_desc {
    int kind;         /* durer_material_kind */
    double phong[7];  /* diffuse rgb, specular rgb, exponent */
    double matrix[16]; /* checker */
    uint32_t a, b;    /* checker */
} vf_material_desc;

/* A light's numbers, so that the translation's lights (taken from durer's
 * scene) are the file's: kind; unit direction (directional) or position
 * (point); colour; constant, linear, quadratic attenuation (point). */
#define VF_LIGHT_NUMBERS 10
typedef struct vf_light_desc {
    double v[VF_LIGHT_NUMBERS];
} vf_light_desc;

typedef struct vf_structure {
    vf_shape *shapes; /* sorted by object id */
    size_t count, cap;
    vf_material_desc *materials;
    size_t material_count, material_cap;
    vf_light_desc *lights;
    size_t light_count, light_cap;
} vf_structure;

/* From a committed scene's introspection.  0, or -1 with a message. */
int vf_structure_of_scene(const durer_scene *s, vf_structure *out, char *err, size_t err_size);
/* From a scene file, read by verify's own reader.  0, or -1 with a message
 * naming the file and line. */
int vf_structure_of_file(const char *path, vf_structure *out, char *err, size_t err_size);
/* 0 when the two are the same (numbers to a relative 1e-12), else -1 with
 * the first difference said. */
int vf_structure_compare(const vf_structure *scene, const vf_structure *file, char *why, size_t why_size);
void vf_structure_free(vf_structure *st);
/* A new light, zeroed, or NULL out of memory. */
vf_light_desc *vf_structure_add_light(vf_structure *st);
/* d[0..9] as vf_light_desc says, from the light's numbers. */
void vf_light_numbers(double d[VF_LIGHT_NUMBERS], int kind, const double dir_or_pos[3], const double color[3],
                      const double attenuation[3]);
/* out = a b (row-major, column vectors: b acts first); out may be a or b. */
void vf_mat_mul(const double a[16], const double b[16], double out[16]);
/* Object id's numbers, transform and material as the file says, over what
 * introspection gave in *o and world: 1 when the file has that object
 * (polygon and mesh vertices then point into *scratch, free() it after),
 * 0 when it does not (nothing changed; the structures differ, and the row
 * FAILs as translation anyway), -1 out of memory. */
int vf_object_from_file(const vf_structure *file, uint32_t id, durer_object_info *o, double world[16],
                        durer_vec3 **scratch);
/* Material k's colours, exponent and checker as the file says, over *mi. */
void vf_material_from_file(const vf_structure *file, uint32_t k, durer_material_info *mi);
/* Room for one more shape (zeroed, world = identity) or material; NULL out of memory. */
vf_shape *vf_structure_add_shape(vf_structure *st);
vf_material_desc *vf_structure_add_material(vf_structure *st);

/* ------------------------------------------------------------ POV-Ray */

/* 16-bit RGB frames, 3 samples per pixel, top row first. */
typedef struct vf_frames {
    int width, height, count;
    uint16_t *rgb[VF_PASS_COUNT];
} vf_frames;

/* What POV-Ray 3.7 says when its worker thread was slow to start (a
 * loaded machine); vf_run_finish runs POV-Ray again then. */
#define VF_POVRAY_THREAD_TIMEOUT "Timed out waiting for worker thread startup"

/* Start POV-Ray on dir/scene.pov (`povray` is the program to run), its log
 * in dir/povray.log; then wait for it and read the frames back.  0, or -1
 * with a message (and the log's tail). */
int vf_povray_start(const char *povray, const char *dir, int width, int height, long *pid, char *err, size_t err_size);
int vf_povray_finish(const char *povray, long pid, const char *dir, int width, int height, vf_frames *frames, char *err,
                     size_t err_size);
/* Where POV-Ray writes frame k in dir. */
void vf_frame_path(const char *dir, int frame, char *path, size_t size);
void vf_frames_free(vf_frames *frames);
/* Read a binary PPM (P6, maxval 255 or 65535) as 16-bit samples scaled to
 * 0..65535.  0, or -1 with a message. */
int vf_ppm_read(const char *path, int *width, int *height, uint16_t **rgb, char *err, size_t err_size);

/* ------------------------------------------------------------- decode */

/* A value in [0, 1] from its coarse 16-bit sample c and a fine sample f of
 * frac(k v): v = (round(k c - f) + f) / k.  Exact when |k c - k v| < 1/2. */
double vf_refine(double coarse, double fine, double k);
/* A unit-interval value from its coarse and fine 16-bit samples. */
double vf_decode_levels(const uint16_t samples[VF_FINE_LEVELS]);
/* The slope pattern's value v for one axis gives n.axis = sin(pi (v - 1/2)). */
double vf_slope_to_component(double v);
/* POV-Ray's frames as hit buffers. */
int vf_decode(const vf_frames *frames, const vf_encoding *enc, const vf_view *view, vf_image *out, char *err,
              size_t err_size);

/* --------------------------------------------------------- thresholds */

/* A limit that holds for the rows run under one method: a line
 * "KEY=VALUE name value" of thresholds.conf. */
typedef struct vf_threshold_override {
    int option, value; /* durer_option, and its value */
    size_t offset;     /* of the limit in vf_thresholds */
    double limit;
} vf_threshold_override;
#define VF_MAX_OVERRIDES 64

typedef struct vf_thresholds {
    double id_agreement_min;     /* percent of pixels */
    double depth_rel_max;        /* hit position and depth, relative */
    double depth_rel_max_single; /* the same when a mesh is single precision */
    double normal_deg_max;
    double image_psnr_min;    /* dB, when the lighting maps exactly */
    double image_pixel_tol;   /* a colour further off than this is probed */
    double probe_px;          /* edge probe distance, in pixels */
    double depth_scale_floor; /* fraction of the hit box diagonal */
    vf_threshold_override overrides[VF_MAX_OVERRIDES];
    int override_count;
} vf_thresholds;

/* Read "name value" lines ('#' comments), and "KEY=VALUE name value" lines
 * for the rows of one method (KEY and VALUE from the option registry).
 * Every name must be known and every threshold given: the file is the one
 * place they live. */
int vf_thresholds_load(const char *path, vf_thresholds *t, char *err, size_t err_size);
/* The limits for a row run under `methods`: base's, with every override
 * whose method the row uses. */
void vf_thresholds_for(const vf_thresholds *base, const cli_methods *methods, vf_thresholds *out);

/* ------------------------------------------------------------ compare */

/* Per-pixel class, for the figures and the heat-maps. */
typedef enum vf_pixel_class {
    VF_PX_MISS = 0,       /* both miss */
    VF_PX_AGREE = 1,      /* same object */
    VF_PX_SILHOUETTE = 2, /* ids differ; durer's id changes within probe_px */
    VF_PX_DISAGREE = 3    /* ids differ elsewhere: a failure */
} vf_pixel_class;

typedef struct vf_result {
    int width, height;
    unsigned char *cls;   /* vf_pixel_class per pixel */
    unsigned char *edge;  /* bit 1: normal, bit 2: colour excused by a probe */
    double *depth_err;    /* relative, NaN where not compared */
    double *position_err; /* relative */
    double *normal_err;   /* degrees */
    double *image_err;    /* max channel |difference| */
    double id_agreement;  /* percent */
    size_t disagree_px, silhouette_px, edge_px;
    size_t tie_px;   /* ids differ, but both hit the same point with the same normal (a shared edge) */
    size_t front_px; /* ids agree, but one renderer met the front side and the other the back */
    double depth_rel_max, depth_rel_p99, position_rel_max, normal_deg_max, image_psnr;
    double depth_scale; /* the floor of depth denominators */
    int status_ok;
    char why[512];         /* the thresholds missed */
    char translation[512]; /* "" or how the two translations differ (a FAIL of its own kind) */
} vf_result;

/* Compare POV-Ray's buffers with durer's; probes cast rays in view. */
int vf_compare(const vf_view *view, const vf_image *durer, const vf_image *pov, const vf_mapping *mapping,
               const vf_thresholds *t, vf_result *r);
void vf_result_free(vf_result *r);
/* The two translations differ (vf_structure_compare's why): FAIL the scene
 * as `translation`. */
void vf_result_translation(vf_result *r, const char *why);
/* The line durer-verify prints for a scene (no newline). */
void vf_result_line(const vf_result *r, const char *name, char *out, size_t size);

/* ---------------------------------------------------------------- run */

typedef struct vf_run_options {
    const char *povray;   /* program to run, "povray" by default */
    const char *work_dir; /* where each run's folder is made, "/tmp" by default */
    int keep;             /* keep the run's folder (SDL, log, frames) */
    vf_thresholds thresholds;
} vf_run_options;

/* Everything one comparison produced, and what it needs on the way. */
typedef struct vf_outcome {
    vf_image durer, pov;
    vf_mapping mapping;
    vf_result result;
    vf_encoding encoding;
    vf_view view;      /* durer's view, which the comparison probes */
    long pid;          /* POV-Ray, while it runs; 0 after */
    char folder[4096]; /* the run's folder ("" once removed) */
} vf_outcome;

/* Render `durer_view` with durer and start POV-Ray on `pov_view` (normally
 * the same view; the harness tests perturb it); then wait and compare.
 * Several runs may be started before the first is finished: POV-Ray
 * spends most of its time asleep between frames.  0, or -1 with a message;
 * free the outcome with vf_outcome_free either way. */
int vf_run_start(const vf_view *durer_view, const vf_view *pov_view, const vf_run_options *opt, vf_outcome *out,
                 char *err, size_t err_size);
int vf_run_finish(const vf_run_options *opt, vf_outcome *out, char *err, size_t err_size);
/* Both in one. */
int vf_run(const vf_view *durer_view, const vf_view *pov_view, const vf_run_options *opt, vf_outcome *out, char *err,
           size_t err_size);
/* Frees the buffers, and stops and cleans up a run that was not finished. */
void vf_outcome_free(vf_outcome *out, const vf_run_options *opt);

/* ------------------------------------------------------------- report */

/* Write an 8-bit RGB PNG through libpng.  0, or -1 with a message. */
int vf_png_write(const char *path, int width, int height, const unsigned char *rgb, char *err, size_t err_size);

/* mkdir -p: 0, or -1 with a message naming the folder and the cause. */
int vf_make_dirs(const char *dir, char *err, size_t err_size);
/* Write size bytes of text to path through path.tmp and a rename, so a
 * reader never sees half a file.  0, or -1 with a message. */
int vf_write_file(const char *path, const char *text, size_t size, char *err, size_t err_size);

/* Text into HTML: < > & and " escaped. */
void vf_put_escaped(FILE *f, const char *s);

typedef struct vf_report vf_report;
/* Make DIR (with parents) and start DIR/index.html.  link_url, when not
 * NULL, is a related report (e.g. "shadows/index.html") linked at the top. */
vf_report *vf_report_open(const char *dir, const vf_thresholds *t, const char *link_url, char *err, size_t err_size);
/* Add one scene: its images and figures (the PNGs are named after the
 * row number, so scenes of the same file name keep their own), or the
 * error that stopped it.  order is the row's place in an unsharded run
 * (vf_row_plan), written to DIR/rows.tsv for --merge-reports.  0, or -1
 * with a message. */
int vf_report_add(vf_report *rep, const char *name, long order, const vf_image *durer, const vf_image *pov, const vf_result *r,
                  const vf_mapping *m, const char *error, char *err, size_t err_size);
/* Write index.html (totals and failures first, then the rows) and
 * rows.tsv (one line per row: order, name, ok or FAIL, why, the row's
 * link), and free.  0, or -1 with a message. */
int vf_report_close(vf_report *rep, char *err, size_t err_size);

/* Join the reports in dirs (each with its rows.tsv) into out/index.html
 * and out/rows.tsv, rows in their unsharded order, each linking to its
 * shard's row: the same totals and FAIL list as one unsharded run.  Sets
 * *passed and *rows; returns a VF_EXIT_ code, with a message. */
int vf_merge_reports(const char *out, const char *const *dirs, int dir_count, int *passed, int *rows, char *err,
                     size_t err_size);

/* ------------------------------------------------------------ options */

/* Exit codes, as the durer command's, plus FAIL.  When several apply, the
 * smallest non-zero one is the exit status (vf_exit_combine): an error
 * means the verdict is incomplete, which matters more than a FAIL. */
enum {
    VF_EXIT_OK = 0,
    VF_EXIT_USAGE = 1,  /* unknown option, a value that is not a number */
    VF_EXIT_INPUT = 2,  /* a scene or thresholds file that cannot be used, a value beyond a limit */
    VF_EXIT_OUTPUT = 3, /* the report, the work folder, POV-Ray: output or system errors */
    VF_EXIT_FAIL = 4    /* every scene ran, and one missed its thresholds */
};
int vf_exit_combine(int a, int b);

#define VF_MAX_SIDE 4096L
#define VF_MAX_JOBS 64L

typedef struct vf_args {
    long width, height; /* height 0: from each camera's aspect */
    long jobs;
    cli_methods methods; /* --accel and --method: every row's */
    int all_methods;     /* also a row per method variant that applies */
    long shard_index, shard_count; /* --shard K/N: scenes K, K+N, ... (0/1: all) */
    int shadows, keep, verbose, help;
    const char *report_dir, *link_report, *thresholds, *povray, *work_dir;
    const char *merge_out; /* --merge-reports OUT: scenes are the shards' report folders */
    char **scenes; /* into argv, in the order given; free() the array */
    int scene_count;
} vf_args;

/* "K/N" with 0 <= K < N <= VF_MAX_SHARDS. */
#define VF_MAX_SHARDS 100000L
int vf_parse_shard(const char *text, long *index, long *count, char *err, size_t err_size);

/* ---------------------------------------------------------------- rows */

/* One row of a run: a scene under a set of methods. */
typedef struct vf_row_plan {
    int scene;           /* index into vf_args.scenes */
    long order;          /* its place in the unsharded run: scene * VF_MAX_VARIANTS + variant */
    cli_methods methods; /* the command line's, and the variant's one change */
    char suffix[96];     /* after the scene's name: "" or "+KEY=VALUE" */
} vf_row_plan;
#define VF_MAX_VARIANTS 1000L

/* The rows of a run: each scene of the shard under the command line's
 * methods, and with --all-methods one more per accelerator and per method
 * value that applies to what the scene holds (vf_method_applies).  0, or
 * -1 out of memory; free(*rows). */
int vf_plan_rows(const vf_args *a, vf_row_plan **rows, int *count, char *err, size_t err_size);
/* 1 when option can change a pixel of the loaded scene s (sphere methods
 * need a sphere, transform methods an instance, ...; an option the table
 * does not know applies to every scene). */
int vf_method_applies(const durer_scene *s, int option);

/* Parse durer-verify's command line (getopt_long: --opt VALUE, --opt=VALUE,
 * scenes between options, "--" ends the options).  thresholds is the
 * default file.  Returns a VF_EXIT_ code, with a message in err. */
int vf_parse_args(int argc, char **argv, const char *thresholds, vf_args *a, char *err, size_t err_size);
/* "W" or "WxH" (H 0 when not given), each side 1..VF_MAX_SIDE. */
int vf_parse_size(const char *text, long *width, long *height, char *err, size_t err_size);
/* The height for a width at a camera's aspect (or square): 0, or
 * VF_EXIT_INPUT when it is beyond VF_MAX_SIDE. */
int vf_height_for(long width, double aspect, long *height, char *err, size_t err_size);
void vf_print_help(FILE *f, const char *thresholds);

#endif
