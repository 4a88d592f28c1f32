/* The assignment solver against exhaustive search, with forbidden and forced entries,
   rectangular both ways. */
#include <doctest/doctest.h>

#include "test_util.h"

#include <cmath>
#include <cstring>
#include <limits>

struct Best {
    int cardinality = -1;
    double cost = 0;
};

/* Exhaustive: every row unmatched or matched to a free allowed column; forced rows fixed. */
static void search(const std::vector<float> &c, int rows, int cols, const std::vector<int> &forced_col,
                   int row, std::vector<char> &used, int card, double cost, Best &best)
{
    if (row == rows) {
        if (card > best.cardinality || (card == best.cardinality && cost < best.cost)) {
            best.cardinality = card;
            best.cost = cost;
        }
        return;
    }
    if (forced_col[row] >= 0) {
        search(c, rows, cols, forced_col, row + 1, used, card + 1, cost + c[row * cols + forced_col[row]], best);
        return;
    }
    search(c, rows, cols, forced_col, row + 1, used, card, cost, best);
    for (int j = 0; j < cols; ++j) {
        float x = c[row * cols + j];
        if (used[j] || !std::isfinite(x)) continue;
        used[j] = 1;
        search(c, rows, cols, forced_col, row + 1, used, card + 1, cost + x, best);
        used[j] = 0;
    }
}

TEST_CASE("assignment equals exhaustive search on thousands of random small problems")
{
    Rng rng(2026);
    const float inf = std::numeric_limits<float>::infinity();
    int checked = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        int rows = 1 + rng.below(6), cols = 1 + rng.below(6);
        double p_forbid = (trial % 4) * 0.2;
        bool integer = trial % 3 == 0; /* many ties */
        std::vector<float> c((size_t)rows * cols);
        for (float &x : c) {
            x = integer ? (float)rng.below(4) : (float)(rng.uniform() * 10 - 3);
            if (rng.uniform() < p_forbid) x = (trial % 2) ? inf : std::numeric_limits<float>::quiet_NaN();
        }
        /* up to two forced pairs on allowed entries, distinct rows and columns */
        std::vector<uint32_t> forced;
        std::vector<int> forced_col(rows, -1);
        std::vector<char> used(cols, 0);
        int want = rng.below(3);
        for (int k = 0; k < want * 4 && (int)forced.size() < 2 * want; ++k) {
            int i = rng.below(rows), j = rng.below(cols);
            if (forced_col[i] >= 0 || used[j] || !std::isfinite(c[i * cols + j])) continue;
            forced_col[i] = j;
            used[j] = 1;
            forced.push_back((uint32_t)i);
            forced.push_back((uint32_t)j);
        }
        Best best;
        search(c, rows, cols, forced_col, 0, used, 0, 0.0, best);

        std::vector<uint32_t> r2c(rows);
        double total = -1;
        REQUIRE(ravac_assign(c.data(), rows, cols, forced.data(), forced.size() / 2, nullptr,
                             r2c.data(), &total) == RAVAC_OK);
        int card = 0;
        double cost = 0;
        std::vector<char> col_used(cols, 0);
        for (int i = 0; i < rows; ++i) {
            if (r2c[i] == RAVAC_NO_MATCH) {
                CHECK(forced_col[i] < 0);
                continue;
            }
            REQUIRE(r2c[i] < (uint32_t)cols);
            CHECK(!col_used[r2c[i]]);
            col_used[r2c[i]] = 1;
            CHECK(std::isfinite(c[i * cols + r2c[i]]));
            if (forced_col[i] >= 0) CHECK(r2c[i] == (uint32_t)forced_col[i]);
            ++card;
            cost += c[i * cols + r2c[i]];
        }
        CHECK(card == best.cardinality);
        CHECK(cost == doctest::Approx(best.cost).epsilon(1e-9));
        CHECK(total == doctest::Approx(cost).epsilon(1e-9));
        ++checked;
    }
    CHECK(checked == 4000);
}

TEST_CASE("assignment: larger problems keep the full cardinality and beat a greedy solution")
{
    Rng rng(7);
    for (int n : {50, 200}) {
        std::vector<float> c((size_t)n * (n + 13));
        for (float &x : c) x = (float)rng.uniform();
        std::vector<uint32_t> r2c(n);
        double total;
        REQUIRE(ravac_assign(c.data(), n, n + 13, nullptr, 0, nullptr, r2c.data(), &total) == RAVAC_OK);
        std::vector<char> used(n + 13, 0);
        for (uint32_t j : r2c) {
            REQUIRE(j < (uint32_t)(n + 13));
            CHECK(!used[j]);
            used[j] = 1;
        }
        /* a greedy row-by-row matching is never better */
        std::fill(used.begin(), used.end(), 0);
        double greedy = 0;
        for (int i = 0; i < n; ++i) {
            int b = -1;
            for (int j = 0; j < n + 13; ++j)
                if (!used[j] && (b < 0 || c[i * (n + 13) + j] < c[i * (n + 13) + b])) b = j;
            used[b] = 1;
            greedy += c[i * (n + 13) + b];
        }
        CHECK(total < greedy);
        /* for uniform costs the optimum is tiny: about 1.6 on average for square n x n */
        CHECK(total < 3.0);
    }
}

TEST_CASE("assignment: bad arguments")
{
    float c[4] = {1, 2, 3, 4};
    uint32_t r2c[2];
    uint32_t same_row[4] = {0, 0, 0, 1};
    uint32_t out_of_range[2] = {0, 2};
    float f[4] = {INFINITY, 1, 1, 1};
    uint32_t forbidden_forced[2] = {0, 0};
    CHECK(ravac_assign(nullptr, 2, 2, nullptr, 0, nullptr, r2c, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_assign(c, 2, 2, nullptr, 0, nullptr, nullptr, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_assign(c, 2, 2, nullptr, 1, nullptr, r2c, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_assign(c, 2, 2, same_row, 2, nullptr, r2c, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_assign(c, 2, 2, out_of_range, 1, nullptr, r2c, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    CHECK(ravac_assign(f, 2, 2, forbidden_forced, 1, nullptr, r2c, nullptr) == RAVAC_ERROR_INVALID_ARGUMENT);
    /* all forbidden: nothing matched, still OK */
    float none[4] = {INFINITY, INFINITY, INFINITY, INFINITY};
    double total = -1;
    CHECK(ravac_assign(none, 2, 2, nullptr, 0, nullptr, r2c, &total) == RAVAC_OK);
    CHECK(r2c[0] == RAVAC_NO_MATCH);
    CHECK(r2c[1] == RAVAC_NO_MATCH);
    CHECK(total == 0.0);
    /* allocation failure at each allocation */
    float big[12] = {3, 1, 2, 5, 4, 6, 9, 8, 7, 1, 1, 1};
    uint32_t forced[2] = {1, 2};
    for (long n = 1; n < 20; ++n) {
        CountingAllocator a;
        a.fail_at = n;
        ravac_allocator al = a.get();
        uint32_t out[3];
        ravac_status st = ravac_assign(big, 3, 4, forced, 1, &al, out, nullptr);
        CHECK((st == RAVAC_OK || st == RAVAC_ERROR_OUT_OF_MEMORY));
        CHECK(a.live == 0);
        if (st == RAVAC_OK) break;
    }
}

/* A problem scaled by a power of two has the same solution: the cost of the solver's
   private "unmatched" columns is in units of the costs' spread. With an absolute one it
   swamped costs below about 1e-17, and on problems with most entries forbidden (so that
   the unmatched columns take part) the solution at scale 2^-80 could cost 5% more than the
   optimum (2 of 200 such problems in a first measurement; this test fails without the
   fix too). */
TEST_CASE("assignment: a power-of-two scale of the costs changes no choice")
{
    Rng rng(77);
    const int rows = 40, cols = 50;
    int differing = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<float> c(rows * cols), small(rows * cols), large(rows * cols);
        for (int i = 0; i < rows * cols; ++i) {
            c[i] = rng.below(10) < 9 ? std::numeric_limits<float>::infinity()
                                     : (float)rng.below(1000) / 1000.0f;
            small[i] = std::ldexp(c[i], -80);
            large[i] = std::ldexp(c[i], 60);
        }
        std::vector<uint32_t> a(rows), b(rows), d(rows);
        double ta = 0, tb = 0, td = 0;
        REQUIRE(ravac_assign(c.data(), rows, cols, nullptr, 0, nullptr, a.data(), &ta) == RAVAC_OK);
        REQUIRE(ravac_assign(small.data(), rows, cols, nullptr, 0, nullptr, b.data(), &tb) == RAVAC_OK);
        REQUIRE(ravac_assign(large.data(), rows, cols, nullptr, 0, nullptr, d.data(), &td) == RAVAC_OK);
        differing += a != b || a != d;
        CHECK(std::ldexp(tb, 80) == ta);
        CHECK(std::ldexp(td, -60) == ta);
    }
    CHECK(differing == 0);
}
