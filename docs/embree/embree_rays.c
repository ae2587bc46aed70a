// Times Embree 3 on exactly the rays of `candela bench rays MESH --export DIR`, with the
// single-ray API (rtcIntersect1 / rtcOccluded1) and Embree's default (medium-quality) BVH, and
// prints the same JSON fields as `candela bench rays --json` so both can be compared side by side.
//
//   apt-get install -y libembree-dev
//   cc -O2 -fopenmp docs/embree/embree_rays.c -lembree3 -o /tmp/embree_rays
//   candela bench rays ../shared/assets/meshes/dragon.ply --threads 1 --export /tmp/rays
//   /tmp/embree_rays /tmp/rays 1           # or: /tmp/embree_rays /tmp/rays 1 robust runs=5
//
// `robust` sets RTC_SCENE_FLAG_ROBUST: Embree's watertight triangle test and conservative box
// test, the guarantees our tracer always gives (Embree's default test is Moeller-Trumbore).
// `runs=N` times the build and each ray set N times and reports the fastest, as
// `candela bench rays --runs N` does.
//
// The file layout is documented in systems/src/bench/ray_export.rs.
#include <embree3/rtcore.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static FILE *open_or_die(const char *dir, const char *name) {
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f) {
        perror(path);
        exit(1);
    }
    return f;
}

static void read_or_die(void *out, size_t size, size_t count, FILE *f, const char *what) {
    if (fread(out, size, count, f) != count) {
        fprintf(stderr, "%s: file too short\n", what);
        exit(1);
    }
}

// Seven floats per ray: origin, direction, t_max.
static float *load_rays(const char *dir, const char *name, size_t *count) {
    FILE *f = open_or_die(dir, name);
    fseek(f, 0, SEEK_END);
    long bytes = ftell(f);
    fseek(f, 0, SEEK_SET);
    float *rays = malloc(bytes);
    read_or_die(rays, 1, bytes, f, name);
    fclose(f);
    *count = bytes / (7 * sizeof(float));
    return rays;
}

static struct RTCRay ray_at(const float *r) {
    struct RTCRay ray;
    memset(&ray, 0, sizeof ray);
    ray.org_x = r[0], ray.org_y = r[1], ray.org_z = r[2];
    ray.dir_x = r[3], ray.dir_y = r[4], ray.dir_z = r[5];
    ray.tnear = 0.0f, ray.tfar = r[6];
    ray.mask = ~0u;
    return ray;
}

// Traces one ray set (closest hits, or any hit with `occlusion`) and returns the seconds it took;
// `hits_out` gets the count of rays that hit (or are occluded).
static double trace_set(RTCScene scene, const float *rays, size_t n, int occlusion, long *hits_out) {
    long hits = 0;
    double start = now();
#pragma omp parallel for schedule(dynamic, 16384) reduction(+ : hits)
    for (size_t i = 0; i < n; i++) {
        struct RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        struct RTCRayHit rh;
        memset(&rh, 0, sizeof rh);
        rh.ray = ray_at(rays + 7 * i);
        if (!occlusion) {
            rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &context, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        } else {
            rtcOccluded1(scene, &context, &rh.ray);
            hits += rh.ray.tfar < 0.0f; // Embree marks an occluded ray with tfar = −∞.
        }
    }
    double seconds = now() - start;
    *hits_out = hits;
    return seconds;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s EXPORT_DIR [THREADS] [robust] [runs=N]\n", argv[0]);
        return 2;
    }
    const char *dir = argv[1];
    int threads = argc > 2 ? atoi(argv[2]) : 1;
    int robust = 0, runs = 1;
    for (int a = 3; a < argc; a++) {
        if (strcmp(argv[a], "robust") == 0)
            robust = 1;
        else if (strncmp(argv[a], "runs=", 5) == 0 && atoi(argv[a] + 5) > 0)
            runs = atoi(argv[a] + 5);
        else {
            fprintf(stderr, "unknown argument: %s\n", argv[a]);
            return 2;
        }
    }
    omp_set_num_threads(threads);
    char config[64];
    snprintf(config, sizeof config, "threads=%d", threads);
    RTCDevice device = rtcNewDevice(config);

    FILE *f = open_or_die(dir, "mesh.bin");
    unsigned counts[2];
    read_or_die(counts, 4, 2, f, "mesh.bin");
    RTCGeometry mesh = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    float *vertices = rtcSetNewGeometryBuffer(mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, counts[0]);
    unsigned *indices = rtcSetNewGeometryBuffer(mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, counts[1]);
    read_or_die(vertices, 12, counts[0], f, "mesh.bin");
    read_or_die(indices, 12, counts[1], f, "mesh.bin");
    fclose(f);
    rtcCommitGeometry(mesh);
    // Committing an unchanged scene does nothing, so each timed build is a new scene.
    RTCScene scene = NULL;
    double build_ms = 1e30;
    for (int run = 0; run < runs; run++) {
        if (scene)
            rtcReleaseScene(scene);
        scene = rtcNewScene(device);
        if (robust)
            rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
        rtcAttachGeometry(scene, mesh);
        double start = now();
        rtcCommitScene(scene);
        double ms = (now() - start) * 1e3;
        build_ms = ms < build_ms ? ms : build_ms;
    }
    rtcReleaseGeometry(mesh);

    const char *sets[3] = {"primary.bin", "incoherent.bin", "shadow.bin"};
    double mrays[3], pct[3];
    for (int s = 0; s < 3; s++) {
        size_t n;
        float *rays = load_rays(dir, sets[s], &n);
        long hits = 0;
        double seconds = 1e30;
        for (int run = 0; run < runs; run++) {
            double elapsed = trace_set(scene, rays, n, s == 2, &hits);
            seconds = elapsed < seconds ? elapsed : seconds;
        }
        mrays[s] = n / seconds / 1e6;
        pct[s] = 100.0 * hits / (n ? n : 1);
        free(rays);
    }
    printf("{\"build_ms\":%.1f,\"primary_mrays\":%.3f,\"incoherent_mrays\":%.3f,\"shadow_mrays\":%.3f,"
           "\"primary_hit_pct\":%.1f,\"incoherent_hit_pct\":%.1f,\"shadow_occluded_pct\":%.1f,\"threads\":%d,"
           "\"runs\":%d,\"robust\":%s}\n",
           build_ms, mrays[0], mrays[1], mrays[2], pct[0], pct[1], pct[2], threads, runs, robust ? "true" : "false");
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
    return 0;
}
