//! [`RenderThread`]: rendering and encoding on their own thread, fed through a bounded channel.

use crate::{
    FrameState, RenderError, RenderSettings, Renderer, SceneGeometry, VideoSink, VideoStats,
};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

/// Frames that may wait in the channel before [`RenderThread::send`] blocks.
const QUEUE_FRAMES: usize = 4;

/// A thread owning a [`Renderer`] and a [`VideoSink`]; the simulation only sends poses.
pub struct RenderThread {
    sender: Option<SyncSender<FrameState>>,
    handle: Option<JoinHandle<Result<VideoStats, RenderError>>>,
    adapter: String,
}

impl RenderThread {
    /// Starts the thread, creating the renderer on it; fails if the renderer cannot be made.
    pub fn spawn(
        geometry: SceneGeometry,
        settings: RenderSettings,
        sink: VideoSink,
    ) -> Result<Self, RenderError> {
        let (sender, frames) = sync_channel(QUEUE_FRAMES);
        let (ready_tx, ready_rx) = sync_channel(1);
        let handle = std::thread::Builder::new()
            .name("forcelab-render".into())
            .spawn(move || {
                let renderer = Renderer::new(&geometry, &settings);
                let adapter = renderer.as_ref().map(Renderer::adapter_info);
                let _ = ready_tx.send(adapter.map_err(|e| e.to_string()));
                run(renderer?, frames, sink)
            })
            .map_err(|e| RenderError::Device(format!("cannot start the render thread: {e}")))?;
        let mut thread = Self {
            sender: Some(sender),
            handle: Some(handle),
            adapter: String::new(),
        };
        match ready_rx.recv() {
            Ok(Ok(adapter)) => {
                thread.adapter = adapter;
                Ok(thread)
            }
            _ => Err(thread.join().err().unwrap_or_else(|| {
                RenderError::Device("render thread stopped during start-up".into())
            })),
        }
    }

    /// The adapter the thread renders with.
    pub fn adapter_info(&self) -> &str {
        &self.adapter
    }

    /// Queues a frame; blocks while the queue is full. Fails if the thread has stopped (the
    /// error itself comes from [`RenderThread::finish`]).
    pub fn send(&self, state: FrameState) -> Result<(), RenderError> {
        let stopped = || RenderError::Device("the render thread has stopped; see finish()".into());
        self.sender
            .as_ref()
            .ok_or_else(stopped)?
            .send(state)
            .map_err(|_| stopped())
    }

    /// Renders what is queued, finalises the video and returns its statistics.
    pub fn finish(mut self) -> Result<VideoStats, RenderError> {
        self.sender = None;
        self.join()
    }

    /// Joins the thread and returns its result.
    fn join(&mut self) -> Result<VideoStats, RenderError> {
        self.sender = None;
        let handle = self
            .handle
            .take()
            .ok_or_else(|| RenderError::Device("render thread already joined".into()))?;
        handle
            .join()
            .map_err(|_| RenderError::Device("the render thread panicked".into()))?
    }
}

impl Drop for RenderThread {
    /// Stops the thread without finalising errors (they are lost unless `finish` was called).
    fn drop(&mut self) {
        if self.handle.is_some() {
            let _ = self.join();
        }
    }
}

/// The thread body: render every frame received, push it to the sink, then finish the sink.
fn run(
    mut renderer: Renderer,
    frames: Receiver<FrameState>,
    mut sink: VideoSink,
) -> Result<VideoStats, RenderError> {
    for state in frames {
        let rgba = renderer.render(&state)?;
        sink.push(rgba)?;
    }
    sink.finish()
}
