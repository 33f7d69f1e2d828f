# lib/features.mk -- the one table of what a build may leave out
# (docs/embedding.md).  The Makefile includes it before it lists the
# library's sources; everything loops over FEATURES (mk/features.mk is
# the test suite of the minimal build).
#
#   make BUILD=build/min DURER_FEATURES="cast mesh bvh"   the minimal core
#   make                                                  everything
#
# A row: a feature and the sources only it needs.  A feature left out
# loses its sources, and the library is compiled with DURER_FEATURE_NAME=0
# (lib/src/feature_set.h): its public calls stay and return
# DURER_ERROR_UNSUPPORTED (lib/src/feature_set.c).  cast, mesh (triangles and
# meshes) and bvh are the core, always built: the automatic structure and
# the render's bundles are the BVH.  Objects do not depend on the flags:
# give each feature set its own BUILD folder.
FEATURE_CORE        := cast mesh bvh
FEATURE_SRC_csg     := lib/src/shapes/csg.c lib/src/shapes/csg_sets.c
FEATURE_SRC_grid    := lib/src/accel/grid/grid.c lib/src/accel/mesh_index.c
FEATURE_SRC_float   := lib/src/shapes/sphere_float.c lib/src/shapes/triangle_float.c
FEATURE_SRC_methods := lib/src/world.c lib/src/shapes/quadric.c lib/src/shapes/parallelepiped.c
FEATURE_SRC_parser  := $(wildcard lib/src/parse/*.c)
FEATURE_SRC_render  := lib/src/render.c lib/src/shade.c lib/src/camera.c lib/src/lights.c \
                       lib/src/accel/bundle.c lib/src/accel/bundle_none.c lib/src/stream.c
FEATURE_SRC_sphere  := lib/src/shapes/sphere.c
FEATURE_SRC_plane   := lib/src/shapes/plane.c
FEATURE_SRC_box     := lib/src/shapes/box.c
FEATURE_SRC_polygon := lib/src/shapes/polygon.c
# threads: the thread pool (threads.c keeps its one-thread loop) and the
# BVH layout's subtrees built at once; without it every thread count means
# the calling thread, and the tree is the same.  make THREADS=0 says the same.
FEATURE_SRC_threads :=
FEATURE_SRC_spawn   := lib/src/spawn.c
FEATURES := csg grid float methods parser render sphere plane box polygon threads spawn
# What a feature needs: scene files name cameras and lights; shadow rays
# are spawned; a polygon bounds its t and its point with the plane's
# (plane.c: dr_plane_surely_beyond, dr_plane_surface).
FEATURE_NEEDS_parser  := render
FEATURE_NEEDS_render  := spawn
FEATURE_NEEDS_polygon := plane

DURER_FEATURES ?= $(FEATURE_CORE) $(FEATURES)
FEATURES_UNKNOWN := $(filter-out $(FEATURE_CORE) $(FEATURES),$(DURER_FEATURES))
$(if $(FEATURES_UNKNOWN),$(error DURER_FEATURES: unknown $(FEATURES_UNKNOWN) (known: $(FEATURE_CORE) $(FEATURES))))
FEATURES_OUT     := $(filter-out $(DURER_FEATURES),$(FEATURES))
# make THREADS=0 leaves threads out, and leaving threads out builds with
# THREADS=0 (no pthreads: the Makefile's -DDURER_THREADS and -lpthread).
ifeq ($(THREADS),0)
FEATURES_OUT     := $(filter-out threads,$(FEATURES_OUT)) threads
endif
ifneq ($(filter threads,$(FEATURES_OUT)),)
$(if $(filter-out 0,$(THREADS)),$(if $(filter command line,$(origin THREADS)),\
    $(error THREADS=$(THREADS) needs the feature threads in DURER_FEATURES)))
THREADS := 0
endif
$(foreach f,$(filter-out $(FEATURES_OUT),$(FEATURES)),$(if $(filter $(FEATURE_NEEDS_$(f)),$(FEATURES_OUT)),\
    $(error DURER_FEATURES: $(f) needs $(FEATURE_NEEDS_$(f)))))
FEATURES_OUT_SRC := $(foreach f,$(FEATURES_OUT),$(FEATURE_SRC_$(f)))
FEATURE_FLAGS    := $(foreach f,$(FEATURES_OUT),-DDURER_FEATURE_$(shell echo $(f) | tr a-z A-Z)=0)
CPPFLAGS_LIB  += $(FEATURE_FLAGS)
