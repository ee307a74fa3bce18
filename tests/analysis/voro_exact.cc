// voro_exact.cc - the test oracle for Laguerre cell volumes: voro++'s own
// library (Debian voro++-dev), the code behind `voro++ -r`, asked for the
// volumes at full double precision (the command line prints %g, six
// digits, which cannot show a 1e-6 relative agreement).
//
//   voro_exact [-p] FILE     FILE: lines "id x y z r" in the unit cube;
//                            -p: periodic in x, y and z (else walls)
// prints "id volume" (%.17g) for every cell, in input order.
#include <voro++.hh>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

int main(int argc, char **argv)
{
    bool periodic = argc == 3 && std::strcmp(argv[1], "-p") == 0;
    const char *path = argv[argc - 1];
    if (argc < 2 || argc > 3 || (argc == 3 && !periodic)) {
        std::fprintf(stderr, "usage: voro_exact [-p] FILE\n");
        return 2;
    }
    std::FILE *f = std::fopen(path, "r");
    if (!f) {
        std::perror(path);
        return 1;
    }
    std::vector<int> id;
    std::vector<double> x, y, z, r;
    int i;
    double a, b, c, d;
    while (std::fscanf(f, "%d %lf %lf %lf %lf", &i, &a, &b, &c, &d) == 5) {
        id.push_back(i);
        x.push_back(a);
        y.push_back(b);
        z.push_back(c);
        r.push_back(d);
    }
    std::fclose(f);
    const int n = (int)id.size();
    // about five particles per block, as the voro++ command does
    int nb = (int)std::ceil(std::cbrt(n / 5.0));
    if (nb < 1)
        nb = 1;
    voro::container_poly con(0, 1, 0, 1, 0, 1, nb, nb, nb, periodic, periodic, periodic, 8);
    for (int k = 0; k < n; k++)
        con.put(k, x[k], y[k], z[k], r[k]);
    std::vector<double> vol(n, -1.0);
    voro::c_loop_all vl(con);
    voro::voronoicell cell;
    if (vl.start())
        do
            if (con.compute_cell(cell, vl))
                vol[vl.pid()] = cell.volume();
        while (vl.inc());
    for (int k = 0; k < n; k++)
        std::printf("%d %.17g\n", id[k], vol[k]);
    return 0;
}
