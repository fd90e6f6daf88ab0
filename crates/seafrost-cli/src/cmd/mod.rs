pub mod bench;
pub mod common;
pub mod faults;
pub mod grade;
pub mod ocean;
pub mod render;
pub mod soak;
pub mod view;
