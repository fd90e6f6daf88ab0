//! The bench's floor pass (`seafrost::gpu::floor`): it copies the HDR image exactly (its CPU
//! twin is the identity), and it can be timed when the adapter has timestamp queries.

use seafrost::gpu::floor::FloorPass;
use seafrost::gpu::readback::read_rgba_f32;

#[test]
fn the_floor_copies_its_source_exactly_and_is_timed() {
    let gpu = crate::common::gpu();
    let floor = FloorPass::new(&gpu, (37, 23));
    let ms = floor.measure(&gpu);
    if gpu.features.contains(wgpu::Features::TIMESTAMP_QUERY) {
        let ms = ms.expect("timed");
        assert!(ms > 0.0 && ms < 1e4, "{ms} ms");
    } else {
        // Without timestamps the pass still runs, untimed.
        assert_eq!(ms, None);
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        floor.record(&mut enc);
        gpu.queue.submit([enc.finish()]);
    }
    let src = read_rgba_f32(&gpu, floor.source()).unwrap();
    let dst = read_rgba_f32(&gpu, floor.target()).unwrap();
    assert_eq!(src.len(), 37 * 23);
    let differ = src.iter().zip(&dst).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "{differ} of {} texels differ", src.len());
    // The pattern is not constant (no fast path for a uniform image).
    assert!(src.iter().any(|p| p != &src[0]));
    crate::common::assert_no_gpu_errors(&gpu);
}
