#include "app/output/output_thread.hpp"

#include <chrono>
#include <utility>

namespace fiberdem::app {

OutputThread::OutputThread(bool background) : background_(background) {
    if (background_) thread_ = std::thread([this] { serve(); });
}

OutputThread::~OutputThread() {
    if (!background_) return;
    {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [this] { return !job_; });
        stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

void OutputThread::wait_idle(std::unique_lock<std::mutex>& lock) {
    if (job_) {
        const auto t0 = std::chrono::steady_clock::now();
        changed_.wait(lock, [this] { return !job_; });
        waited_seconds_ +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

void OutputThread::submit(std::function<void()> job) {
    if (!background_) {
        job();
        return;
    }
    {
        std::unique_lock lock(mutex_);
        wait_idle(lock);
        job_ = std::move(job);
    }
    changed_.notify_all();
}

void OutputThread::wait() {
    if (!background_) return;
    std::unique_lock lock(mutex_);
    wait_idle(lock);
}

void OutputThread::serve() {
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [this] { return stop_ || job_; });
        if (!job_) return;  // stop_, and nothing left to write
        lock.unlock();
        std::exception_ptr error;
        try {
            job_();
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        // The job's copy of the state is freed here, before the loop may hand in the next one.
        job_ = nullptr;
        if (error && !error_) error_ = error;
        changed_.notify_all();
    }
}

}  // namespace fiberdem::app
