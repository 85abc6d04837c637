// The output thread (app/output/output_thread.hpp): jobs run one at a time in the order given,
// the caller waits only for the job before, and a job's exception reaches the caller at its
// next call, the same exception a synchronous write would have thrown.

#include "app/output/output_thread.hpp"

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace fiberdem::app {

TEST_CASE("output thread: jobs run in order, off the calling thread", "[output]") {
    for (const bool background : {false, true}) {
        std::vector<int> done;
        std::vector<std::thread::id> where;
        {
            OutputThread writer(background);
            for (int k = 0; k < 5; ++k) {
                writer.submit([&, k] {
                    std::this_thread::sleep_for(std::chrono::milliseconds(2));
                    done.push_back(k);
                    where.push_back(std::this_thread::get_id());
                });
            }
            writer.wait();
            CHECK(done == std::vector<int>{0, 1, 2, 3, 4});
        }
        for (const auto& id : where) CHECK((id == std::this_thread::get_id()) == !background);
    }
}

TEST_CASE("output thread: the caller goes on while a job runs, and waits for the one before",
          "[output]") {
    OutputThread writer(true);
    std::atomic<bool> release{false}, finished{false};
    writer.submit([&] {
        while (!release.load()) std::this_thread::yield();
        finished = true;
    });
    CHECK_FALSE(finished.load());  // submit returned while the job still runs
    std::thread opener([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        release = true;
    });
    writer.submit([] {});  // waits for the first job
    CHECK(finished.load());
    CHECK(writer.waited_seconds() > 0.0);
    opener.join();
    writer.wait();
}

TEST_CASE("output thread: a job's error comes back at the next call, once", "[output]") {
    for (const bool background : {false, true}) {
        OutputThread writer(background);
        bool later_ran = false;
        const auto fail = [] { throw std::runtime_error("out/particles_000003.vtu: disk full"); };
        if (background) {
            writer.submit(fail);
            CHECK_THROWS_WITH(writer.submit([&] { later_ran = true; }),
                              "out/particles_000003.vtu: disk full");
            CHECK_FALSE(later_ran);        // the job after the failed one is not started
            CHECK_NOTHROW(writer.wait());  // reported once
        } else {
            CHECK_THROWS_WITH(writer.submit(fail), "out/particles_000003.vtu: disk full");
        }
        writer.submit([&] { later_ran = true; });
        writer.wait();
        CHECK(later_ran);
    }
}

}  // namespace fiberdem::app
