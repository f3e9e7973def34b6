#include "embree_floor.h"

#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

namespace irad::bench {
namespace {

template <class F>
double onThreads(size_t count, unsigned threads, F&& work) {
    threads = std::max(1u, threads);
    auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t)
        pool.emplace_back([&, t] { work(count * t / threads, count * (t + 1) / threads); });
    work(0, count / threads);
    for (auto& th : pool) th.join();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RaySet makeRays(const TriangleSoup& soup, size_t count, float sceneRadius, uint64_t seed) {
    std::vector<double> cdf;
    double total = 0;
    for (size_t t = 0; t < soup.triangleCount(); ++t) {
        const glm::vec3& a = soup.positions[soup.indices[3 * t]];
        const glm::vec3& b = soup.positions[soup.indices[3 * t + 1]];
        const glm::vec3& c = soup.positions[soup.indices[3 * t + 2]];
        total += 0.5 * double(glm::length(glm::cross(b - a, c - a)));
        cdf.push_back(total);
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    RaySet rays;
    rays.origins.reserve(count);
    rays.directions.reserve(count);
    while (rays.origins.size() < count) {
        size_t t = size_t(std::lower_bound(cdf.begin(), cdf.end(), u01(rng) * total) - cdf.begin());
        t = std::min(t, soup.triangleCount() - 1);
        uint32_t i0 = soup.indices[3 * t], i1 = soup.indices[3 * t + 1], i2 = soup.indices[3 * t + 2];
        double s = std::sqrt(u01(rng)), v = u01(rng);
        float b0 = float(1 - s), b1 = float(v * s), b2 = 1.0f - b0 - b1;
        glm::vec3 p = b0 * soup.positions[i0] + b1 * soup.positions[i1] + b2 * soup.positions[i2];
        glm::vec3 n = b0 * soup.normals[i0] + b1 * soup.normals[i1] + b2 * soup.normals[i2];
        if (!(glm::dot(n, n) > 0)) continue;
        n = glm::normalize(n);
        glm::vec3 tg, bt;
        float sign = std::copysign(1.0f, n.z), a = -1.0f / (sign + n.z), c = n.x * n.y * a;
        tg = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
        bt = glm::vec3(c, sign + n.y * n.y * a, -n.y);
        double r = std::sqrt(u01(rng)), phi = 2 * M_PI * u01(rng);
        float x = float(r * std::cos(phi)), y = float(r * std::sin(phi)), z = std::sqrt(std::max(0.0f, 1 - x * x - y * y));
        rays.origins.push_back(p + n * (1e-4f * sceneRadius));
        rays.directions.push_back(glm::normalize(x * tg + y * bt + z * n));
    }
    return rays;
}

std::unique_ptr<EmbreeFloor> EmbreeFloor::create(const TriangleSoup& soup) {
    std::unique_ptr<EmbreeFloor> f(new EmbreeFloor());
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) return nullptr;
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), soup.positions.size()));
    for (size_t i = 0; i < soup.positions.size(); ++i) {
        v[3 * i] = soup.positions[i].x;
        v[3 * i + 1] = soup.positions[i].y;
        v[3 * i + 2] = soup.positions[i].z;
    }
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(uint32_t), soup.triangleCount()));
    std::copy(soup.indices.begin(), soup.indices.end(), idx);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene);
    f->device_ = device;
    f->scene_ = scene;
    return f;
}

EmbreeFloor::~EmbreeFloor() {
    if (scene_) rtcReleaseScene(RTCScene(scene_));
    if (device_) rtcReleaseDevice(RTCDevice(device_));
}

double EmbreeFloor::trace(const RaySet& rays, unsigned threads, uint64_t* hits) const {
    std::atomic<uint64_t> found{0};
    RTCScene scene = RTCScene(scene_);
    double s = onThreads(rays.origins.size(), threads, [&](size_t begin, size_t end) {
        uint64_t local = 0;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (size_t i = begin; i < end; ++i) {
            RTCRayHit rh;
            rh.ray.org_x = rays.origins[i].x;
            rh.ray.org_y = rays.origins[i].y;
            rh.ray.org_z = rays.origins[i].z;
            rh.ray.dir_x = rays.directions[i].x;
            rh.ray.dir_y = rays.directions[i].y;
            rh.ray.dir_z = rays.directions[i].z;
            rh.ray.tnear = 0.0f;
            rh.ray.tfar = INFINITY;
            rh.ray.time = 0.0f;
            rh.ray.mask = ~0u;
            rh.ray.id = 0;
            rh.ray.flags = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &context, &rh);
            local += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
        found += local;
    });
    if (hits) *hits = found;
    return s;
}

double traceRayScene(const RayScene& scene, const RaySet& rays, unsigned threads, uint64_t* hits) {
    std::atomic<uint64_t> found{0};
    double s = onThreads(rays.origins.size(), threads, [&](size_t begin, size_t end) {
        uint64_t local = 0;
        for (size_t i = begin; i < end; ++i) local += scene.intersect(rays.origins[i], rays.directions[i]).hit;
        found += local;
    });
    if (hits) *hits = found;
    return s;
}

}  // namespace irad::bench
