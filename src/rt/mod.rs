//! Real-time helpers for the shells (sim server, robot daemon, match runner): a fixed-rate pacer
//! that never drops a tick, and the statistics a person needs to judge a loop on a VM that wakes
//! sleeping threads late. No zenoh and no tokio here, and nothing of the robot: the motion loop
//! that drives a brain with this pacer is `crate::motion_loop`.

mod latest_slot;
mod pacer;
mod percentiles;

pub use latest_slot::LatestSlot;

pub use pacer::{bare_sleep_loop, LoopStats, Pacer, MAX_CATCH_UP};
pub use percentiles::{Percentiles, Summary};

/// Asks the kernel to run the calling thread under SCHED_FIFO at `priority` (1..=99), as real
/// robots run their motion loops. Needs root or CAP_SYS_NICE; returns the OS error otherwise.
pub fn set_realtime_priority(priority: i32) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        let param = libc::sched_param {
            sched_priority: priority,
        };
        // SAFETY: plain syscall on the calling thread with a valid parameter block.
        let rc =
            unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
        if rc != 0 {
            return Err(std::io::Error::from_raw_os_error(rc));
        }
        Ok(())
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = priority;
        Err(std::io::Error::new(
            std::io::ErrorKind::Unsupported,
            "SCHED_FIFO is Linux-only here",
        ))
    }
}

/// Linux lets a thread ask for 1 ns of timer slack instead of the default 50 µs: the kernel then
/// does not defer our wake-ups to batch them with others'.
pub fn tighten_timer_slack() {
    #[cfg(target_os = "linux")]
    // SAFETY: PR_SET_TIMERSLACK takes an integer and only affects the calling thread.
    unsafe {
        libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong, 0, 0, 0);
    }
}
