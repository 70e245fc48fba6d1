// Pinocchio C++ J_g timings for bench/ (not part of symgen).
//
// The model is the one symgen/reference/pinocchio_model.py builds (build_pinocchio_model),
// saved by Python with Model.saveToText and loaded here, so this program builds nothing
// itself. J_g is computed as that reference does: the centroidal momentum map Ag
// (computeCentroidalMap) and the end-effector frame Jacobian (LOCAL_WORLD_ALIGNED),
// J_g = J[:, 6:] - J[:, :6] Ag[:, :6]^-1 Ag[:, 6:], in two formulations:
//   bench_pin_jg        computeFrameJacobian (a second kinematics pass), as the reference;
//   bench_pin_jg_1pass  getFrameJacobian from the joint Jacobians computeCentroidalMap
//                       already filled (one pass).
// bench/pinocchio_cpp.py compiles this file twice: against libpinocchio_default (-O2) and
// header-only (-O3 -march=native), the strongest build.
//
// Also built as a shared library (-DPIN_BENCH_SHARED -fPIC -shared) that bench/ loads into
// the Python process beside the symgen C library, so that both are timed in one process,
// interleaved (bench/bench_compare.py): pinb_open / pinb_jg / pinb_time / pinb_close below.
//
// usage: pinocchio_bench MODEL.txt STATES.txt REPS BATCHES
//   STATES.txt: K, then K rows quat (w x y z) theta (n)
// prints one JSON object: {"n", "K", "jg": [K x 6n column-major], "jg_1pass": [...],
// "jg_ns": [BATCHES], "jg_1pass_ns": [BATCHES], "jg_calls", "jg_1pass_calls"}
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/serialization.hpp>
#include <Eigen/LU>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

namespace pin = pinocchio;
using Mat6 = Eigen::Matrix<double, 6, 6>;

struct Work {
    pin::Data::Matrix6x J, base_map, Jg;
    Eigen::PartialPivLU<Mat6> lu;
    Work(int nv, int n) : J(6, nv), base_map(6, n), Jg(6, n) {}
};

// The measured functions (not inlined, so that callgrind can count each alone with
// --toggle-collect=bench_pin_jg / bench_pin_jg_1pass).
extern "C" __attribute__((noinline)) void bench_pin_jg(const pin::Model &model, pin::Data &data,
                                                       const Eigen::VectorXd &q, pin::FrameIndex fid,
                                                       int n, Work &w)
{
    const auto &Ag = pin::computeCentroidalMap(model, data, q);
    w.J.setZero();
    pin::computeFrameJacobian(model, data, q, fid, pin::LOCAL_WORLD_ALIGNED, w.J);
    w.lu.compute(Ag.leftCols<6>());
    w.base_map.noalias() = w.lu.solve(Ag.rightCols(n));
    w.Jg = w.J.rightCols(n);
    w.Jg.noalias() -= w.J.leftCols<6>() * w.base_map;
}

extern "C" __attribute__((noinline)) void bench_pin_jg_1pass(const pin::Model &model, pin::Data &data,
                                                             const Eigen::VectorXd &q,
                                                             pin::FrameIndex fid, int n, Work &w)
{
    const auto &Ag = pin::computeCentroidalMap(model, data, q);
    pin::updateFramePlacement(model, data, fid);
    w.J.setZero();
    pin::getFrameJacobian(model, data, fid, pin::LOCAL_WORLD_ALIGNED, w.J);
    w.lu.compute(Ag.leftCols<6>());
    w.base_map.noalias() = w.lu.solve(Ag.rightCols(n));
    w.Jg = w.J.rightCols(n);
    w.Jg.noalias() -= w.J.leftCols<6>() * w.base_map;
}

using JgFn = void (*)(const pin::Model &, pin::Data &, const Eigen::VectorXd &, pin::FrameIndex, int,
                      Work &);

static void print_jg(const char *key, JgFn fn, const pin::Model &model, pin::Data &data,
                     const std::vector<Eigen::VectorXd> &qs, pin::FrameIndex fid, int n, Work &w)
{
    std::printf(", \"%s\": [", key);
    for (size_t k = 0; k < qs.size(); ++k) {
        fn(model, data, qs[k], fid, n, w);
        std::printf("%s[", k ? ", " : "");
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < 6; ++i) std::printf("%s%.17g", (i || j) ? ", " : "", w.Jg(i, j));
        std::printf("]");
    }
    std::printf("]");
}

static double time_jg(JgFn fn, const pin::Model &model, pin::Data &data,
                      const std::vector<Eigen::VectorXd> &qs, pin::FrameIndex fid, int n, Work &w,
                      int reps, double &sink)
{
    using clk = std::chrono::steady_clock;
    const auto t0 = clk::now();
    for (int r = 0; r < reps; ++r)
        for (const auto &q : qs) {
            fn(model, data, q, fid, n, w);
            sink += w.Jg(0, 0);
        }
    const auto t1 = clk::now();
    return std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(reps) * double(qs.size()));
}

// ---- the in-process interface (a C ABI for ctypes). The shared build hides every other
// symbol (-fvisibility=hidden, -Bsymbolic): the Python process may already hold the pin
// wheel's libpinocchio_default with the same inline templates built with other flags.
#define PINB_API extern "C" __attribute__((visibility("default")))
struct PinBench {
    pin::Model model;
    pin::Data data;
    std::vector<Eigen::VectorXd> qs;
    pin::FrameIndex fid;
    int n;
    Work w;
    double sink;
    PinBench(const pin::Model &m, std::vector<Eigen::VectorXd> q)
        : model(m), data(m), qs(std::move(q)), fid(m.getFrameId("ee")), n(m.nv - 6), w(m.nv, m.nv - 6),
          sink(0.0) {}
};

// states: K rows quat (w x y z) theta (n), as the states file; returns NULL on any error
PINB_API void *pinb_open(const char *model_path, const double *states, int K, int n)
{
    try {
        pin::Model model;
        model.loadFromText(model_path);
        if (!model.existFrame("ee") || model.nv - 6 != n || K < 1) return nullptr;
        std::vector<Eigen::VectorXd> qs(K, Eigen::VectorXd::Zero(model.nq));
        for (int k = 0; k < K; ++k) {
            const double *s = states + long(k) * (4 + n);
            const double r = 1.0 / std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + s[3] * s[3]);
            qs[k](3) = s[1] * r; qs[k](4) = s[2] * r; qs[k](5) = s[3] * r; qs[k](6) = s[0] * r;
            for (int i = 0; i < n; ++i) qs[k](7 + i) = s[4 + i];
        }
        return new PinBench(model, std::move(qs));
    } catch (...) {
        return nullptr;
    }
}

PINB_API void pinb_close(void *h) { delete static_cast<PinBench *>(h); }

// J_g at state k (6 x n column-major) of the formulation one_pass (1) or two passes (0)
PINB_API int pinb_jg(void *h, int one_pass, int k, double *out)
{
    PinBench &b = *static_cast<PinBench *>(h);
    if (k < 0 || k >= int(b.qs.size())) return 1;
    (one_pass ? bench_pin_jg_1pass : bench_pin_jg)(b.model, b.data, b.qs[k], b.fid, b.n, b.w);
    for (int j = 0; j < b.n; ++j)
        for (int i = 0; i < 6; ++i) out[j * 6 + i] = b.w.Jg(i, j);
    return 0;
}

// ns per J_g evaluation over every state, reps times (loop in C++)
PINB_API double pinb_time(void *h, int one_pass, int reps)
{
    PinBench &b = *static_cast<PinBench *>(h);
    return time_jg(one_pass ? bench_pin_jg_1pass : bench_pin_jg, b.model, b.data, b.qs, b.fid, b.n, b.w,
                   reps, b.sink);
}

#ifndef PIN_BENCH_SHARED
int main(int argc, char **argv)
{
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s MODEL.txt STATES.txt REPS BATCHES\n", argv[0]);
        return 2;
    }
    pin::Model model;
    model.loadFromText(argv[1]);
    const int reps = std::atoi(argv[3]), batches = std::atoi(argv[4]);
    if (!model.existFrame("ee") || reps < 1 || batches < 1) {
        std::fprintf(stderr, "no frame 'ee' in %s, or bad REPS / BATCHES\n", argv[1]);
        return 2;
    }
    const pin::FrameIndex fid = model.getFrameId("ee");
    const int n = model.nv - 6;
    std::ifstream in(argv[2]);
    int K = 0;
    in >> K;
    std::vector<Eigen::VectorXd> qs(K > 0 ? K : 0, Eigen::VectorXd::Zero(model.nq));
    for (auto &q : qs) {
        double w, x, y, z;
        in >> w >> x >> y >> z;
        const double s = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
        // free-flyer position 0: J_g does not depend on the base position (a base
        // translation moves every body alike)
        q(3) = x * s; q(4) = y * s; q(5) = z * s; q(6) = w * s;
        for (int i = 0; i < n; ++i) in >> q(7 + i);
    }
    if (!in || K < 1) {
        std::fprintf(stderr, "bad states file %s\n", argv[2]);
        return 2;
    }
    pin::Data data(model);
    Work w(model.nv, n);
    double sink = 0.0;
    std::printf("{\"n\": %d, \"K\": %d", n, K);
    print_jg("jg", bench_pin_jg, model, data, qs, fid, n, w);
    print_jg("jg_1pass", bench_pin_jg_1pass, model, data, qs, fid, n, w);
    const struct { const char *key; JgFn fn; } timed[] = {{"jg_ns", bench_pin_jg},
                                                          {"jg_1pass_ns", bench_pin_jg_1pass}};
    for (const auto &t : timed) {
        std::printf(", \"%s\": [", t.key);
        for (int bt = 0; bt < batches; ++bt)
            std::printf("%s%.3f", bt ? ", " : "", time_jg(t.fn, model, data, qs, fid, n, w, reps, sink));
        std::printf("]");
    }
    // calls of each function: K to print, K * reps * batches timed
    std::printf(", \"calls_per_function\": %ld, \"sink\": %.3g}\n", long(K) * (1 + long(reps) * batches), sink);
    return 0;
}
#endif
