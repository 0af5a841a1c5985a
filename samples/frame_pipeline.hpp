// The frame loop of omnipara_unwarp as three stages that overlap: one thread decodes, the
// calling thread unwarps, one thread encodes, with a few frames in flight between them, so that
// a video goes at the pace of its slowest stage rather than of the three in turn. The frames
// keep their order: each stage takes them first in, first out.
#ifndef OMNIPARA_SAMPLES_FRAME_PIPELINE_HPP
#define OMNIPARA_SAMPLES_FRAME_PIPELINE_HPP

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace omnipara_samples {

/// A first-in first-out queue between threads. pop waits for an item; once the queue is
/// closed, pop returns false when it is empty, and push drops what it is given.
template <class T>
class ClosableQueue
{
public:
    void push(T item)
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (closed_)
                return;
            items_.push_back(std::move(item));
        }
        ready_.notify_one();
    }

    bool pop(T& item)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return closed_ || !items_.empty(); });
        if (items_.empty())
            return false;
        item = std::move(items_.front());
        items_.pop_front();
        return true;
    }

    void close()
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            closed_ = true;
        }
        ready_.notify_all();
    }

private:
    std::mutex mutex_;
    std::condition_variable ready_;
    std::deque<T> items_;
    bool closed_ = false;
};

/// Runs read, process and write over every frame: read(in) fills `in` with the next input and
/// returns false at the end (it runs in a thread of its own), process(in, out) runs in the
/// calling thread, and write(out) in a thread of its own. `depth` inputs and as many outputs
/// exist (reused, so that their buffers are allocated once), which bounds the frames in flight.
/// The first exception of any stage stops all three and is rethrown here, after the threads
/// have ended; write has then seen exactly the frames that process finished before it.
template <class In, class Out>
void runFramePipeline(const std::function<bool(In&)>& read,
                      const std::function<void(const In&, Out&)>& process,
                      const std::function<void(const Out&)>& write, int depth = 3)
{
    std::vector<In> inputs(depth);
    std::vector<Out> outputs(depth);
    ClosableQueue<In*> freeInputs, readInputs;
    ClosableQueue<Out*> freeOutputs, doneOutputs;
    for (int i = 0; i < depth; ++i)
    {
        freeInputs.push(&inputs[i]);
        freeOutputs.push(&outputs[i]);
    }
    std::mutex failureMutex;
    std::exception_ptr failure;
    auto fail = [&](std::exception_ptr e) {
        {
            std::lock_guard<std::mutex> lock(failureMutex);
            if (!failure)
                failure = e;
        }
        freeInputs.close(), readInputs.close(), freeOutputs.close(), doneOutputs.close();
    };

    std::thread reader([&] {
        try
        {
            In* in = nullptr;
            while (freeInputs.pop(in) && read(*in))
                readInputs.push(in);
        }
        catch (...)
        {
            fail(std::current_exception());
        }
        readInputs.close();  // the end of the input
    });
    std::thread writer([&] {
        try
        {
            Out* out = nullptr;
            while (doneOutputs.pop(out))
            {
                write(*out);
                freeOutputs.push(out);
            }
        }
        catch (...)
        {
            fail(std::current_exception());
        }
    });
    try
    {
        In* in = nullptr;
        Out* out = nullptr;
        while (readInputs.pop(in) && freeOutputs.pop(out))
        {
            process(*in, *out);
            freeInputs.push(in);
            doneOutputs.push(out);
        }
    }
    catch (...)
    {
        fail(std::current_exception());
    }
    // The writer finishes what was processed, then ends; the reader ends on the closed queue.
    doneOutputs.close();
    freeInputs.close();
    reader.join();
    writer.join();
    if (failure)
        std::rethrow_exception(failure);
}

}  // namespace omnipara_samples

#endif  // OMNIPARA_SAMPLES_FRAME_PIPELINE_HPP
