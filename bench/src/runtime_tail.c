/* The H_s^-1 H tail of the step terms (eqs. (6)-(7)) in plain C, for bench/bench_options.py:
 * the "compute it in the runtime instead of symbolically" option. Same formulas as
 * symgen/model.py (symmetric adjugate inverse of H_s), dense column-major.
 *   X = H_s^-1 H; J_lm_w = -X; J_lm_v = -(JTw / M + [-r_0]x X);
 *   J_g = J_m + [[I, -[p_e - r_0]x], [0, I]] [J_lm_v; J_lm_w]  */
typedef double real;

void runtime_tail(int n, double M, const real *Hs, const real *H, const real *JTw,
                  const real *Jm, const real *p_e, const real *r_0, real *Jg, real *Jlm_w)
{
    const real a00 = Hs[0], a01 = Hs[3], a02 = Hs[6], a11 = Hs[4], a12 = Hs[7], a22 = Hs[8];
    const real c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const real c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
    const real inv_det = 1.0 / (a00 * c00 + a01 * c01 + a02 * c02);
    const real s0 = -r_0[0], s1 = -r_0[1], s2 = -r_0[2];          /* r_0g = -r_0 */
    const real d0 = p_e[0] - r_0[0], d1 = p_e[1] - r_0[1], d2 = p_e[2] - r_0[2];
    const real invM = 1.0 / M;
    int j;
    for (j = 0; j < n; ++j) {
        const real *h = H + 3 * j, *t = JTw + 3 * j, *m = Jm + 6 * j;
        real *g = Jg + 6 * j, *w = Jlm_w + 3 * j;
        const real x0 = inv_det * (c00 * h[0] + c01 * h[1] + c02 * h[2]);
        const real x1 = inv_det * (c01 * h[0] + c11 * h[1] + c12 * h[2]);
        const real x2 = inv_det * (c02 * h[0] + c12 * h[1] + c22 * h[2]);
        /* J_lm_v = -(JTw / M + S x X), S x X = s x x */
        const real v0 = -(t[0] * invM + (s1 * x2 - s2 * x1));
        const real v1 = -(t[1] * invM + (s2 * x0 - s0 * x2));
        const real v2 = -(t[2] * invM + (s0 * x1 - s1 * x0));
        const real w0 = -x0, w1 = -x1, w2 = -x2;
        /* J_g = J_m + [v - d x w; w] */
        g[0] = m[0] + (v0 - (d1 * w2 - d2 * w1));
        g[1] = m[1] + (v1 - (d2 * w0 - d0 * w2));
        g[2] = m[2] + (v2 - (d0 * w1 - d1 * w0));
        g[3] = m[3] + w0;
        g[4] = m[4] + w1;
        g[5] = m[5] + w2;
        w[0] = w0;
        w[1] = w1;
        w[2] = w2;
    }
}
