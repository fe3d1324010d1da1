#include "mlod/skeleton/rigid_fit.hpp"

#include <cmath>

namespace mlod {
namespace {

// Eigenvector of the largest eigenvalue of a symmetric 4x4 matrix (cyclic Jacobi).
glm::dvec4 largestEigenvector(double a[4][4]) noexcept {
    double v[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    for (int sweep = 0; sweep < 32; ++sweep) {
        double off = 0.0, diag = 0.0;
        for (int p = 0; p < 4; ++p) {
            diag += a[p][p] * a[p][p];
            for (int q = p + 1; q < 4; ++q) off += a[p][q] * a[p][q];
        }
        if (off <= 1e-30 * diag || off == 0.0) break;
        for (int p = 0; p < 3; ++p)
            for (int q = p + 1; q < 4; ++q) {
                if (a[p][q] == 0.0) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (int k = 0; k < 4; ++k) {  // columns p, q
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 4; ++k) {  // rows p, q
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 4; ++k) {
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    int best = 0;
    for (int k = 1; k < 4; ++k)
        if (a[k][k] > a[best][best]) best = k;
    return glm::dvec4(v[0][best], v[1][best], v[2][best], v[3][best]);
}

}  // namespace

void RigidFitSums::add(double w, const glm::dvec3& pa, const glm::dvec3& pb) noexcept {
    weight += w;
    a += w * pa;
    b += w * pb;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) ab[r][c] += w * pa[r] * pb[c];
}

bool fitRigid(const RigidFitSums& sums, glm::dquat& out_rotation, glm::dvec3& out_translation) noexcept {
    if (!(sums.weight > 0.0)) return false;
    const glm::dvec3 ca = sums.a / sums.weight, cb = sums.b / sums.weight;
    double s[3][3];  // centred cross-covariance sum w (a - ca)(b - cb)^T
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) s[r][c] = sums.ab[r][c] - sums.weight * ca[r] * cb[c];
    const double xx = s[0][0], xy = s[0][1], xz = s[0][2], yx = s[1][0], yy = s[1][1], yz = s[1][2];
    const double zx = s[2][0], zy = s[2][1], zz = s[2][2];
    double n[4][4] = {{xx + yy + zz, yz - zy, zx - xz, xy - yx},
                      {yz - zy, xx - yy - zz, xy + yx, zx + xz},
                      {zx - xz, xy + yx, -xx + yy - zz, yz + zy},
                      {xy - yx, zx + xz, yz + zy, -xx - yy + zz}};
    const glm::dvec4 q = largestEigenvector(n);  // (w, x, y, z)
    const double len = glm::length(q);
    if (!(len > 0.0)) return false;
    out_rotation = glm::dquat(q[0] / len, q[1] / len, q[2] / len, q[3] / len);
    out_translation = cb - out_rotation * ca;
    return true;
}

}  // namespace mlod
