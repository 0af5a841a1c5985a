// Every Embree call of the project: one device, one scene of one triangle mesh, and the
// queries. Errors reach the device's error callback, in place of a check after each call (as
// Embree's tutorials do); it records the message, and the constructor throws it as a
// cv::Exception once the scene is built (an exception must not unwind through Embree).
#include <cmath>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "tracer.hpp"

namespace cv {
namespace omnipara {
namespace render {
namespace detail {

namespace {

void onEmbreeError(void* userPtr, RTCError code, const char* message)
{
    std::string& error = *static_cast<std::string*>(userPtr);
    if (error.empty())
        error = "Embree error " + std::to_string(static_cast<int>(code)) + ": " +
                (message ? message : "(no message)");
}

}  // namespace

struct Tracer::Impl
{
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    std::string error;  ///< the first error the callback saw

    ~Impl()
    {
        if (scene)
            rtcReleaseScene(scene);    // release the scene (and its geometry)
        if (device)
            rtcReleaseDevice(device);  // release the device
    }
};

Tracer::Tracer(const Scene& input) : impl_(new Impl)
{
    CV_Assert(!input.triangles.empty());
    impl_->device = rtcNewDevice(nullptr);  // a device with the default configuration
    if (!impl_->device)
        CV_Error(Error::StsError, "Embree: cannot create a device (error " +
                 std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceErrorFunction(impl_->device, onEmbreeError, &impl_->error);  // errors: callback
    impl_->scene = rtcNewScene(impl_->device);  // an empty scene
    RTCGeometry mesh = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);  // one mesh
    float* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(               // its vertices
            mesh, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
            input.vertices.size()));
    for (size_t i = 0; i < input.vertices.size(); ++i)
        for (int c = 0; c < 3; ++c)
            vertices[3 * i + c] = input.vertices[i][c];
    unsigned* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(          // its triangles
            mesh, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
            input.triangles.size()));
    for (size_t i = 0; i < input.triangles.size(); ++i)
        for (int c = 0; c < 3; ++c)
            indices[3 * i + c] = static_cast<unsigned>(input.triangles[i][c]);
    rtcCommitGeometry(mesh);                      // the mesh is complete
    rtcAttachGeometry(impl_->scene, mesh);        // into the scene (geometry id 0)
    rtcReleaseGeometry(mesh);                     // the scene holds it now
    rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);  // a better BVH: many rays
    rtcCommitScene(impl_->scene);                 // build the BVH
    if (!impl_->error.empty())
        CV_Error(Error::StsError, impl_->error);
}

Tracer::~Tracer() = default;

void Tracer::intersect(const TraceRay* rays, TraceHit* hits, int n) const
{
    // One buffer a thread, kept between calls (the renderer calls once a pixel).
    thread_local std::vector<RTCRayHit> batch;
    batch.resize(n);
    for (int i = 0; i < n; ++i)
    {
        RTCRayHit& r = batch[i];
        r.ray.org_x = rays[i].origin[0];
        r.ray.org_y = rays[i].origin[1];
        r.ray.org_z = rays[i].origin[2];
        r.ray.dir_x = rays[i].direction[0];
        r.ray.dir_y = rays[i].direction[1];
        r.ray.dir_z = rays[i].direction[2];
        r.ray.tnear = 0;
        r.ray.tfar = rays[i].tfar;
        r.ray.time = 0;
        r.ray.mask = 0xFFFFFFFFu;
        r.ray.id = static_cast<unsigned>(i);
        r.ray.flags = 0;
        r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);               // a context for this query
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // the rays of neighbouring samples
    rtcIntersect1M(impl_->scene, &context, batch.data(), static_cast<unsigned>(n),
                   sizeof(RTCRayHit));               // closest hits of the stream
    for (int i = 0; i < n; ++i)
    {
        const RTCRayHit& r = batch[i];
        TraceHit& h = hits[i];
        h.hit = r.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        h.t = r.ray.tfar;
        h.triangle = h.hit ? static_cast<int>(r.hit.primID) : -1;
        const Vec3f ng(r.hit.Ng_x, r.hit.Ng_y, r.hit.Ng_z);
        h.normal = h.hit ? ng / static_cast<float>(norm(ng)) : Vec3f();
    }
}

bool Tracer::occluded(const TraceRay& query) const
{
    RTCRay r;
    r.org_x = query.origin[0];
    r.org_y = query.origin[1];
    r.org_z = query.origin[2];
    r.dir_x = query.direction[0];
    r.dir_y = query.direction[1];
    r.dir_z = query.direction[2];
    r.tnear = 0;
    r.tfar = query.tfar;
    r.time = 0;
    r.mask = 0xFFFFFFFFu;
    r.id = 0;
    r.flags = 0;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);             // a context for this query
    rtcOccluded1(impl_->scene, &context, &r);      // any hit before tfar sets tfar to -inf
    return r.tfar < 0;
}

}  // namespace detail
}  // namespace render
}  // namespace omnipara
}  // namespace cv
