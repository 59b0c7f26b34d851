#pragma once
// Pixel adjacency on the sphere: columns wrap across the seam (u = 0 ≡ 1), and the row beyond a
// pole is the same row half a turn away, so a region around a pole is one region.

namespace lumis {

template <typename Fn>
inline void forEachSphereNeighbour(int i, int j, int width, int height, Fn&& fn)
{
    for (int dj = -1; dj <= 1; ++dj) {
        int nj = j + dj;
        int shift = 0;
        if (nj < 0) {
            nj = 0;
            shift = width / 2;
        } else if (nj >= height) {
            nj = height - 1;
            shift = width / 2;
        }
        for (int di = -1; di <= 1; ++di) {
            if (di == 0 && dj == 0)
                continue;
            int ni = (i + di + shift) % width;
            if (ni < 0)
                ni += width;
            if (ni == i && nj == j)
                continue;
            fn(ni, nj);
        }
    }
}

} // namespace lumis
