#pragma once
// A thread of its own for the output files, so that writing a state overlaps the time loop
// (issue 18): the loop hands it a job that owns a copy of what is written, and goes on. Only
// one job is in flight: the loop waits when the previous state is still being written, so that
// a slow disk slows the run instead of filling the memory with copies.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace fiberdem::app {

class OutputThread {
  public:
    /// background = false: every job runs at once on the calling thread (the same files, the
    /// same bytes; for tests and for --sync-output).
    explicit OutputThread(bool background);
    /// Waits for the job in flight; an error it had is dropped (call wait() to see it).
    ~OutputThread();
    OutputThread(const OutputThread&) = delete;
    OutputThread& operator=(const OutputThread&) = delete;

    /// Waits for the previous job (rethrowing its exception, if it failed), then starts `job`.
    /// Jobs run in the order given.
    void submit(std::function<void()> job);

    /// Waits until no job is in flight; rethrows the exception of a job that failed, once.
    void wait();

    /// Seconds the calling thread has waited in submit and wait for a job to finish.
    double waited_seconds() const { return waited_seconds_; }

  private:
    void serve();
    void wait_idle(std::unique_lock<std::mutex>& lock);

    bool background_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::function<void()> job_;  // the job in flight, or empty
    std::exception_ptr error_;   // of the last job that failed, until reported
    bool stop_ = false;
    double waited_seconds_ = 0.0;
    std::thread thread_;  // last: started once the members above exist
};

}  // namespace fiberdem::app
