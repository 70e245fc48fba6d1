// Pinocchio C++ reference timings for bench/ (not part of symgen).
//
// J_g is computed as symgen/reference/pinocchio_model.py does: the centroidal momentum map
// Ag (computeCentroidalMap) and the end-effector frame Jacobian (computeFrameJacobian,
// LOCAL_WORLD_ALIGNED), J_g = J[:, 6:] - J[:, :6] Ag[:, :6]^-1 Ag[:, 6:].
// The "step" adds what one planner step needs beyond J_g (Jlm_w, the EE pose from the same
// kinematics pass) and the step of docs/planner.md for mode 1 (constant damping, Euler) in
// Eigen: M = Jg Jg^T + lambda^2 I, Cholesky, 8 inverse-iteration sweeps for sigma, solve,
// qdot = Jg^T y, w_0 = Jlm_w qdot, theta += dt qdot, quaternion update.
//
// usage: pinocchio_bench INPUT REPS BATCHES   (INPUT: see bench/pinocchio.py write_input)
// prints one JSON object: {"n", "jg": [K x 6n column-major], "jg_1pass": [...], "jg_ns": [...],
// "jg_1pass_ns": [...], "step_ns": [...], "jg_calls"}
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

namespace pin = pinocchio;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

static Mat3 read_mat3(std::istream &in)
{
    Mat3 m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) in >> m(i, j);
    return m;
}

static Vec3 read_vec3(std::istream &in)
{
    Vec3 v;
    in >> v(0) >> v(1) >> v(2);
    return v;
}

static pin::JointModel joint_model(int type, const Vec3 &axis)
{
    const bool ex = axis == Vec3::UnitX(), ey = axis == Vec3::UnitY(), ez = axis == Vec3::UnitZ();
    if (type == 0) {
        if (ex) return pin::JointModelRX();
        if (ey) return pin::JointModelRY();
        if (ez) return pin::JointModelRZ();
        return pin::JointModelRevoluteUnaligned(axis);
    }
    if (ex) return pin::JointModelPX();
    if (ey) return pin::JointModelPY();
    if (ez) return pin::JointModelPZ();
    return pin::JointModelPrismaticUnaligned(axis);
}

struct Bench {
    pin::Model model;
    pin::FrameIndex fid = 0;
    int n = 0;
};

// Same construction as build_pinocchio_model in symgen/reference/pinocchio_model.py.
static Bench read_model(std::istream &in)
{
    Bench b;
    in >> b.n;
    pin::Model &model = b.model;
    model.gravity.setZero();
    double m0;
    in >> m0;
    Mat3 I0 = read_mat3(in);
    Vec3 offset = read_vec3(in);
    pin::JointIndex parent =
        model.addJoint(0, pin::JointModelFreeFlyer(), pin::SE3::Identity(), "base_free");
    model.appendBodyToJoint(parent, pin::Inertia(m0, Vec3::Zero(), I0), pin::SE3::Identity());
    for (int i = 0; i < b.n; ++i) {
        int type;
        in >> type;
        Vec3 axis = read_vec3(in);
        Mat3 rot = read_mat3(in);
        double m;
        in >> m;
        Vec3 a = read_vec3(in);
        Mat3 I = read_mat3(in);
        Vec3 bb = read_vec3(in);
        pin::JointIndex jid = model.addJoint(parent, joint_model(type, axis), pin::SE3(rot, offset),
                                             "joint" + std::to_string(i + 1));
        model.appendBodyToJoint(jid, pin::Inertia(m, a, I), pin::SE3::Identity());
        parent = jid;
        offset = a + bb;
    }
    Mat3 Re = read_mat3(in);
    b.fid = model.addFrame(pin::Frame("ee", parent, pin::SE3(Re, offset), pin::OP_FRAME));
    return b;
}

// J_g at q: the measured function (not inlined, so that callgrind can count it alone with
// --toggle-collect=bench_pin_jg).
extern "C" __attribute__((noinline)) void bench_pin_jg(
    const pin::Model &model, pin::Data &data, const Eigen::VectorXd &q, pin::FrameIndex fid,
    int n, pin::Data::Matrix6x &J, Eigen::PartialPivLU<Mat6> &lu, pin::Data::Matrix6x &base_map,
    pin::Data::Matrix6x &Jg)
{
    const auto &Ag = pin::computeCentroidalMap(model, data, q);
    J.setZero();
    pin::computeFrameJacobian(model, data, q, fid, pin::LOCAL_WORLD_ALIGNED, J);
    lu.compute(Ag.leftCols<6>());
    base_map.noalias() = lu.solve(Ag.rightCols(n));
    Jg = J.rightCols(n);
    Jg.noalias() -= J.leftCols<6>() * base_map;
}

// The same J_g with one kinematics pass: computeCentroidalMap also fills data.oMi and the
// joint Jacobians data.J, so the frame Jacobian can be read from them (getFrameJacobian).
extern "C" __attribute__((noinline)) void bench_pin_jg_1pass(
    const pin::Model &model, pin::Data &data, const Eigen::VectorXd &q, pin::FrameIndex fid,
    int n, pin::Data::Matrix6x &J, Eigen::PartialPivLU<Mat6> &lu, pin::Data::Matrix6x &base_map,
    pin::Data::Matrix6x &Jg)
{
    const auto &Ag = pin::computeCentroidalMap(model, data, q);
    pin::updateFramePlacement(model, data, fid);
    J.setZero();
    pin::getFrameJacobian(model, data, fid, pin::LOCAL_WORLD_ALIGNED, J);
    lu.compute(Ag.leftCols<6>());
    base_map.noalias() = lu.solve(Ag.rightCols(n));
    Jg = J.rightCols(n);
    Jg.noalias() -= J.leftCols<6>() * base_map;
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s INPUT REPS BATCHES\n", argv[0]);
        return 2;
    }
    std::ifstream in(argv[1]);
    const int reps = std::atoi(argv[2]), batches = std::atoi(argv[3]);
    Bench b = read_model(in);
    const int n = b.n;
    int K;
    in >> K;
    std::vector<Eigen::VectorXd> qs(K, Eigen::VectorXd::Zero(b.model.nq));
    for (int k = 0; k < K; ++k) {
        double w, x, y, z;
        in >> w >> x >> y >> z;
        const double s = 1.0 / std::sqrt(w * w + x * x + y * y + z * z);
        // free-flyer position 0: J_g does not depend on the base position (a base
        // translation moves every body alike)
        qs[k](3) = x * s; qs[k](4) = y * s; qs[k](5) = z * s; qs[k](6) = w * s;
        for (int i = 0; i < n; ++i) in >> qs[k](7 + i);
    }
    if (!in) {
        std::fprintf(stderr, "bad input\n");
        return 2;
    }
    const pin::Model &model = b.model;
    pin::Data data(model);
    pin::Data::Matrix6x J(6, model.nv), Jg(6, n), base_map(6, n);
    Eigen::MatrixXd Jlm_w(3, n);
    Eigen::VectorXd qdot(n), theta(n);
    Eigen::PartialPivLU<Mat6> lu;
    Eigen::LLT<Mat6> llt;
    double sink = 0.0;

    long jg_calls = 0;
    auto eval_jg = [&](const Eigen::VectorXd &q) {
        bench_pin_jg(model, data, q, b.fid, n, J, lu, base_map, Jg);
        ++jg_calls;
    };

    std::printf("{\"n\": %d, \"K\": %d, \"jg\": [", n, K);
    for (int k = 0; k < K; ++k) {
        eval_jg(qs[k]);
        std::printf("%s[", k ? ", " : "");
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < 6; ++i) std::printf("%s%.17g", (i || j) ? ", " : "", Jg(i, j));
        std::printf("]");
    }
    std::printf("], \"jg_1pass\": [");
    for (int k = 0; k < K; ++k) {
        bench_pin_jg_1pass(model, data, qs[k], b.fid, n, J, lu, base_map, Jg);
        std::printf("%s[", k ? ", " : "");
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < 6; ++i) std::printf("%s%.17g", (i || j) ? ", " : "", Jg(i, j));
        std::printf("]");
    }
    std::printf("], \"jg_ns\": [");
    using clk = std::chrono::steady_clock;
    for (int bt = 0; bt < batches; ++bt) {
        auto t0 = clk::now();
        for (int r = 0; r < reps; ++r)
            for (int k = 0; k < K; ++k) {
                eval_jg(qs[k]);
                sink += Jg(0, 0);
            }
        auto t1 = clk::now();
        std::printf("%s%.3f", bt ? ", " : "",
                    std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(reps) * K));
    }
    std::printf("], \"jg_1pass_ns\": [");
    for (int bt = 0; bt < batches; ++bt) {
        auto t0 = clk::now();
        for (int r = 0; r < reps; ++r)
            for (int k = 0; k < K; ++k) {
                bench_pin_jg_1pass(model, data, qs[k], b.fid, n, J, lu, base_map, Jg);
                sink += Jg(0, 0);
            }
        auto t1 = clk::now();
        std::printf("%s%.3f", bt ? ", " : "",
                    std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(reps) * K));
    }
    std::printf("], \"step_ns\": [");
    const double lam2 = 1e-4, dt = 0.01;
    const Vec6 bvec = (Vec6() << 0.001, -0.002, 0.003, 0.0005, -0.001, 0.002).finished();
    for (int bt = 0; bt < batches; ++bt) {
        auto t0 = clk::now();
        for (int r = 0; r < reps; ++r)
            for (int k = 0; k < K; ++k) {
                const Eigen::VectorXd &q = qs[k];
                eval_jg(q);  // includes the forward kinematics pass for the EE pose
                const pin::SE3 &ee = pin::updateFramePlacement(model, data, b.fid);
                const Mat3 R0 = data.oMi[1].rotation();
                Jlm_w.noalias() = -R0 * base_map.bottomRows<3>();
                Mat6 Mc;
                Mc.noalias() = Jg * Jg.transpose();
                Mc.diagonal().array() += lam2;
                llt.compute(Mc);
                Vec6 x = Vec6::Constant(1.0 / std::sqrt(6.0));
                for (int it = 0; it < 8; ++it) {
                    Vec6 yv = llt.solve(x);
                    x = yv / yv.norm();
                }
                const double sigma = std::sqrt(std::max(x.dot(Mc * x) - lam2, 0.0));
                const Vec6 yv = llt.solve(bvec);
                qdot.noalias() = Jg.transpose() * yv;
                theta = q.tail(n) + dt * qdot;
                const Vec3 w0 = Jlm_w * qdot;
                const Vec3 v = w0 * dt;
                const double nv = v.norm();
                Eigen::Quaterniond inc(1.0, v(0) / 2, v(1) / 2, v(2) / 2);
                if (nv >= 1e-8) {
                    const double s = std::sin(nv / 2) / nv;
                    inc = Eigen::Quaterniond(std::cos(nv / 2), s * v(0), s * v(1), s * v(2));
                }
                Eigen::Quaterniond qb(q(6), q(3), q(4), q(5));
                Eigen::Quaterniond qn = inc * qb;
                qn.normalize();
                sink += theta(0) + qn.w() + sigma + ee.translation()(0);
            }
        auto t1 = clk::now();
        std::printf("%s%.3f", bt ? ", " : "",
                    std::chrono::duration<double, std::nano>(t1 - t0).count() / (double(reps) * K));
    }
    std::printf("], \"jg_calls\": %ld, \"sink\": %.3g}\n", jg_calls, sink);
    return 0;
}
