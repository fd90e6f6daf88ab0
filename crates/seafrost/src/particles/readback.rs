//! A GPU → CPU readback of the draw lists' counts that never stalls (the same scheme as the
//! water's occlusion query, `water/reflection.rs`): two staging buffers, each copied into on
//! a frame when it is free and mapped asynchronously after the submission; a count arrives a
//! frame or two late.

use crate::gpu::Gpu;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

const FREE: u8 = 0;
const PENDING: u8 = 1;
const MAPPED: u8 = 2;

pub struct AsyncReadback {
    staging: [wgpu::Buffer; 2],
    state: [Arc<AtomicU8>; 2],
    recording: Option<usize>,
    next: usize,
    latest: Option<Vec<u8>>,
}

impl AsyncReadback {
    pub fn new(gpu: &Gpu, label: &str, size: u64) -> AsyncReadback {
        let staging = [0, 1].map(|_| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        });
        AsyncReadback {
            staging,
            state: [Arc::new(AtomicU8::new(FREE)), Arc::new(AtomicU8::new(FREE))],
            recording: None,
            next: 0,
            latest: None,
        }
    }

    /// Collect finished readbacks (before recording a frame).
    pub fn collect(&mut self) {
        for i in 0..2 {
            if self.state[i].load(Ordering::Acquire) == MAPPED {
                if let Ok(view) = self.staging[i].get_mapped_range(..) {
                    self.latest = Some(view.to_vec());
                }
                self.staging[i].unmap();
                self.state[i].store(FREE, Ordering::Release);
            }
        }
    }

    /// Copy `src` into a free staging buffer, if there is one this frame.
    pub fn copy_from(&mut self, encoder: &mut wgpu::CommandEncoder, src: &wgpu::Buffer) {
        self.recording =
            (self.state[self.next].load(Ordering::Acquire) == FREE).then_some(self.next);
        if let Some(i) = self.recording {
            encoder.copy_buffer_to_buffer(src, 0, &self.staging[i], 0, self.staging[i].size());
        }
    }

    /// After the frame's submission: start mapping the buffer copied into.
    pub fn after_submit(&mut self) {
        if let Some(i) = self.recording.take() {
            self.state[i].store(PENDING, Ordering::Release);
            let st = self.state[i].clone();
            self.staging[i].map_async(wgpu::MapMode::Read, .., move |r| {
                st.store(if r.is_ok() { MAPPED } else { FREE }, Ordering::Release);
            });
            self.next = 1 - i;
        }
    }

    /// The latest bytes read back.
    pub fn latest(&self) -> Option<&[u8]> {
        self.latest.as_deref()
    }

    /// Forget the latest result (the lists were re-made).
    pub fn clear(&mut self) {
        self.latest = None;
    }
}
