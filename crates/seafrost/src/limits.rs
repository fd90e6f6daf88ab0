//! Every limit on what seafrost accepts, in one place (`docs/RELIABILITY.md` lists them).
//!
//! A limit exists so that input, however small the file that states it, cannot make the
//! program allocate without bound, run without end, or read what it was not given. Each is
//! checked *before* the work or the allocation it guards, and each refusal names the limit.
//!
//! * **Files** are read by [`read_file`] / [`read_text`]: only regular files (a FIFO would
//!   block, `/dev/zero` never ends), never more than the kind's cap.
//! * **Paths inside files** (textures, glTF files, glTF URIs, looks) are resolved by
//!   [`resolve`]: relative to the file that names them and inside the scene's folder, unless
//!   the caller chose [`PathPolicy::Anywhere`] (the CLI's `--allow-any-path`).
//! * **Sizes and counts** are the constants below; the renderer also checks the adapter's
//!   own limits (texture side, buffer size) when it creates its resources.
//!
//! This module is the bottom layer: it imports nothing from the crate.

use std::fmt;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

const MIB: u64 = 1 << 20;

/// Largest side of a rendered or graded image, in pixels.
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// Most pixels of a rendered image (8K UHD, 7680 × 4320). The frame keeps about a dozen
/// full-size targets; at this size they take about 2.5 GB, and a CPU rasteriser needs as
/// much again to draw into them (`--width 16384 --height 9216` aborted inside LLVM on GL).
pub const MAX_RENDER_PIXELS: u64 = 7680 * 4320;
/// Most pixels of an image given to `seafrost grade` (8192 × 8192, 67 M: a 16384 × 4096
/// panorama, or 8K UHD twice over). Graded in linear float at 16 bytes a pixel, that is 1.1 GB;
/// the declared size is checked from the header, before anything is allocated.
pub const MAX_GRADE_PIXELS: u64 = 8192 * 8192;
/// Largest side of a texture a scene or glTF file refers to, in texels.
pub const MAX_TEXTURE_SIDE: u32 = 8192;
/// Most texels of such a texture (8192 × 8192; 256 MiB as RGBA8). The decoder is also held to
/// 16 bytes a texel of this (a 16-bit RGBA PNG decodes to 8, then converts).
pub const MAX_TEXTURE_PIXELS: u64 = 8192 * 8192;
/// Largest scene time a command starts at, in seconds (about 11.6 days; an `f32` time there
/// still resolves 1/16 s).
pub const MAX_TIME: f32 = 1.0e6;
/// Largest coordinate of a position in a scene, in metres (|x| ≤ 1000 km). Positions are
/// `f32` on the GPU: there they still resolve 6 cm, and the sky, shadows and water keep
/// working; a camera at 3e38 m or `sea.level = 1e38` gave a flat colour or black.
pub const MAX_COORDINATE: f32 = 1.0e6;
/// Scale factors of an object, each in [1 / this, this].
pub const MAX_SCALE: f32 = 1.0e6;
/// Most frames one `render` writes.
pub const MAX_FRAMES: u64 = 1_000_000;
/// Most frames `bench` measures.
pub const MAX_BENCH_FRAMES: u32 = 100_000;
/// Most warm-up frames before the first measured or written one.
pub const MAX_WARMUP: u32 = 10_000;
/// Most sub-frames of `render --motion-reference`.
pub const MAX_MOTION_REFERENCE: u32 = 4096;
/// Largest factor of `seafrost render --supersample N` (N× width and height: 16 samples a
/// pixel; the large image is held to [`MAX_RENDER_PIXELS`] and the device's texture size).
pub const MAX_SUPERSAMPLE: u32 = 4;
/// Most vertices of all the meshes of one scene, generated or imported (32 M, about 1 GB of
/// vertex data). Larger scenes are refused before their geometry is built.
pub const MAX_SCENE_VERTICES: u64 = 32 << 20;
/// Most triangle indices of all the meshes of one scene (96 M, 32 M triangles).
pub const MAX_SCENE_INDICES: u64 = 96 << 20;

/// Most vertices of one mesh (4 M: 192 MiB of interleaved vertex data, under the 256 MiB
/// buffer every wgpu device allows).
pub const MAX_MESH_VERTICES: u64 = 4 << 20;
/// Most triangle indices of one mesh (24 M, 96 MiB).
pub const MAX_MESH_INDICES: u64 = 24 << 20;
/// Most vertices of one static reflection batch: the batcher starts a new batch rather than
/// grow one past this (1 M vertices, 48 MiB).
pub const MAX_BATCH_VERTICES: u64 = 1 << 20;

/// Check a mesh of `vertices` and `indices` against the per-mesh limits and, added to
/// `scene` (the scene's totals so far), against the scene's; the message names the limit.
pub fn check_geometry(vertices: u64, indices: u64, scene: (u64, u64)) -> Result<(), String> {
    let over = |n: u64, what: &str, max: u64, of: &str| {
        Err(format!(
            "{n} {what} is over the limit of {max} {what} {of} (seafrost::limits)"
        ))
    };
    if vertices > MAX_MESH_VERTICES {
        return over(vertices, "vertices", MAX_MESH_VERTICES, "a mesh");
    }
    if indices > MAX_MESH_INDICES {
        return over(indices, "indices", MAX_MESH_INDICES, "a mesh");
    }
    let (v, i) = (scene.0 + vertices, scene.1 + indices);
    if v > MAX_SCENE_VERTICES {
        return over(v, "vertices", MAX_SCENE_VERTICES, "a scene");
    }
    if i > MAX_SCENE_INDICES {
        return over(i, "indices", MAX_SCENE_INDICES, "a scene");
    }
    Ok(())
}

/// The kinds of file seafrost reads, each with its cap on the file's size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A scene file (TOML).
    Scene,
    /// A look or a look schedule (TOML).
    Look,
    /// A `.cube` 3D LUT (text; a 256³ table is about 450 MB).
    Cube,
    /// A glTF or glb file, or a buffer it names.
    Gltf,
    /// A texture image a scene or glTF file names.
    Texture,
    /// An image given to `seafrost grade`.
    Image,
}

impl FileKind {
    /// The largest file of this kind that is read.
    pub const fn max_bytes(self) -> u64 {
        match self {
            FileKind::Scene => 16 * MIB,
            FileKind::Look => 16 * MIB,
            FileKind::Cube => 512 * MIB,
            FileKind::Gltf => 1024 * MIB,
            FileKind::Texture => 256 * MIB,
            FileKind::Image => 2048 * MIB,
        }
    }

    /// The kind, as the error messages name it.
    pub const fn name(self) -> &'static str {
        match self {
            FileKind::Scene => "scene files",
            FileKind::Look => "look files",
            FileKind::Cube => ".cube files",
            FileKind::Gltf => "glTF files",
            FileKind::Texture => "textures",
            FileKind::Image => "images",
        }
    }

    /// Every kind, for the documentation's table.
    pub const ALL: [FileKind; 6] = [
        FileKind::Scene,
        FileKind::Look,
        FileKind::Cube,
        FileKind::Gltf,
        FileKind::Texture,
        FileKind::Image,
    ];
}

/// A file that was not read, and why. The message does not repeat the path: callers put it
/// in front.
#[derive(Debug)]
pub enum FileError {
    /// The operating system's error (missing, no permission, ...).
    Io(std::io::Error),
    /// Not a regular file: a folder, a FIFO, a device such as `/dev/zero`, a socket.
    NotRegular(&'static str),
    /// Larger than the kind's cap.
    TooLarge { len: u64, kind: FileKind },
    /// Text that is not UTF-8, with the 1-based line and column of the first bad byte.
    NotUtf8 { line: usize, column: usize },
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileError::Io(e) => write!(f, "{e}"),
            FileError::NotRegular(what) => write!(f, "is {what}, not a regular file"),
            FileError::TooLarge { len, kind } => write!(
                f,
                "is {}, over the limit of {} for {}",
                bytes(*len),
                bytes(kind.max_bytes()),
                kind.name()
            ),
            FileError::NotUtf8 { line, column } => {
                write!(f, "line {line}, column {column}: not UTF-8 text")
            }
        }
    }
}

impl std::error::Error for FileError {}

impl From<FileError> for std::io::Error {
    fn from(e: FileError) -> Self {
        match e {
            FileError::Io(e) => e,
            other => std::io::Error::new(std::io::ErrorKind::InvalidData, other.to_string()),
        }
    }
}

/// A size in bytes as people read it: "16 MiB", "4.2 GB" for odd sizes.
pub fn bytes(n: u64) -> String {
    if n >= MIB && n % MIB == 0 {
        format!("{} MiB", n / MIB)
    } else if n >= 1_000_000_000 {
        format!("{:.1} GB", n as f64 / 1e9)
    } else if n >= 1_000_000 {
        format!("{:.1} MB", n as f64 / 1e6)
    } else {
        format!("{n} bytes")
    }
}

fn not_regular(meta: &std::fs::Metadata) -> Option<&'static str> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO");
        }
        if t.is_char_device() || t.is_block_device() {
            return Some("a device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a file")
}

/// Read a whole regular file of `kind`, refusing other files and files over the kind's cap.
///
/// The type is checked on the path before it is opened (opening a FIFO for reading blocks
/// until a writer comes) and again on the open file; at most cap + 1 bytes are ever read, so
/// a file that grows while it is read is refused too.
pub fn read_file(path: &Path, kind: FileKind) -> Result<Vec<u8>, FileError> {
    let meta = std::fs::metadata(path).map_err(FileError::Io)?;
    if let Some(what) = not_regular(&meta) {
        return Err(FileError::NotRegular(what));
    }
    let max = kind.max_bytes();
    if meta.len() > max {
        return Err(FileError::TooLarge {
            len: meta.len(),
            kind,
        });
    }
    let file = std::fs::File::open(path).map_err(FileError::Io)?;
    let meta = file.metadata().map_err(FileError::Io)?;
    if let Some(what) = not_regular(&meta) {
        return Err(FileError::NotRegular(what));
    }
    let mut data = Vec::with_capacity(meta.len() as usize);
    file.take(max + 1)
        .read_to_end(&mut data)
        .map_err(FileError::Io)?;
    if data.len() as u64 > max {
        return Err(FileError::TooLarge {
            len: data.len() as u64,
            kind,
        });
    }
    Ok(data)
}

/// [`read_file`], as UTF-8 text.
pub fn read_text(path: &Path, kind: FileKind) -> Result<String, FileError> {
    utf8(read_file(path, kind)?)
}

/// Bytes as UTF-8 text, or the line and column of the first byte that is not.
pub fn utf8(data: Vec<u8>) -> Result<String, FileError> {
    String::from_utf8(data).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // The valid prefix is UTF-8 by definition.
        let good = std::str::from_utf8(good).unwrap_or("");
        let line = good.matches('\n').count() + 1;
        let column = good.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        FileError::NotUtf8 { line, column }
    })
}

/// Whether a file may name files outside the scene's folder.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PathPolicy {
    /// Relative paths that stay inside the root folder (the default).
    #[default]
    Confined,
    /// Any path, absolute or climbing with `..` (the CLI's `--allow-any-path`).
    Anywhere,
}

/// Where files named inside a file are looked for: relative to `dir` (the naming file's
/// folder), and, unless the policy is [`PathPolicy::Anywhere`], only inside `root` (the
/// scene file's folder, or the glTF file's when it is loaded alone).
#[derive(Clone, Debug)]
pub struct AssetDir {
    pub dir: PathBuf,
    pub root: PathBuf,
    pub policy: PathPolicy,
}

impl AssetDir {
    /// A folder that is its own root.
    pub fn new(dir: &Path, policy: PathPolicy) -> AssetDir {
        AssetDir {
            dir: dir.to_path_buf(),
            root: dir.to_path_buf(),
            policy,
        }
    }

    /// The same root and policy, looking relative to another folder (a glTF file's).
    pub fn at(&self, dir: &Path) -> AssetDir {
        AssetDir {
            dir: dir.to_path_buf(),
            ..self.clone()
        }
    }

    /// The path that `rel`, as written in a file, names; see [`resolve`].
    pub fn resolve(&self, rel: &str) -> Result<PathBuf, String> {
        resolve(&self.root, &self.dir, rel, self.policy)
    }

    /// Resolve `rel` and read it as a file of `kind`, with the path in the message.
    pub fn read(&self, rel: &str, kind: FileKind) -> Result<Vec<u8>, String> {
        let p = self.resolve(rel)?;
        read_file(&p, kind).map_err(|e| format!("cannot read '{}': {e}", p.display()))
    }
}

/// Resolve a path written inside a file.
///
/// Under [`PathPolicy::Confined`] the path must be relative, and must stay inside `root`,
/// both as written (`..` may not climb out) and once symbolic links are followed, so that a
/// scene cannot read `/etc/passwd` as a vertex buffer. Under [`PathPolicy::Anywhere`] it is
/// simply joined to `dir`.
pub fn resolve(root: &Path, dir: &Path, rel: &str, policy: PathPolicy) -> Result<PathBuf, String> {
    let joined = dir.join(rel);
    if policy == PathPolicy::Anywhere {
        return Ok(joined);
    }
    let refuse = |why: &str| {
        Err(format!(
            "'{rel}' {why}; files must be inside the scene's folder ({}), or allowed with \
             --allow-any-path",
            root.display()
        ))
    };
    if Path::new(rel).is_absolute() || rel.starts_with('/') || rel.starts_with('\\') {
        return refuse("is an absolute path");
    }
    // Lexically: `dir` relative to `root`, then the components of `rel`.
    let Ok(inside) = dir.strip_prefix(root) else {
        return refuse("is outside the root folder");
    };
    let mut depth: i64 = 0;
    for c in inside.components().chain(Path::new(rel).components()) {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return refuse("climbs out of the scene's folder");
                }
            }
            Component::RootDir | Component::Prefix(_) => return refuse("is an absolute path"),
        }
    }
    // Through symbolic links: only when both exist (a missing file is the reader's error).
    if let (Ok(real_root), Ok(real)) = (root.canonicalize(), joined.canonicalize())
        && !real.starts_with(&real_root)
    {
        return refuse(&format!("leads to {} through a link", real.display()));
    }
    Ok(joined)
}

/// The `image` crate's limits for decoding a texture: the side and the allocation are held
/// to [`MAX_TEXTURE_SIDE`] and [`MAX_TEXTURE_PIXELS`] before any pixel is decoded (a PNG of a
/// few hundred bytes may declare 65536² pixels).
pub fn texture_decode_limits() -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    limits.max_alloc = Some(MAX_TEXTURE_PIXELS * 16);
    limits
}

/// Decode a texture image (PNG, JPEG, ...) to RGBA8 within [`texture_decode_limits`].
pub fn decode_texture(bytes: &[u8]) -> Result<image::RgbaImage, String> {
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| e.to_string())?;
    reader.limits(texture_decode_limits());
    Ok(reader.decode().map_err(|e| e.to_string())?.to_rgba8())
}

/// Check an image size against a side and a pixel budget; the message names both.
pub fn check_image(w: u32, h: u32, max_pixels: u64) -> Result<(), String> {
    if w == 0 || h == 0 {
        return Err(format!("{w}x{h} has no pixels"));
    }
    if w > MAX_IMAGE_SIDE || h > MAX_IMAGE_SIDE {
        return Err(format!(
            "{w}x{h} is over the limit of {MAX_IMAGE_SIDE} pixels per side"
        ));
    }
    let px = w as u64 * h as u64;
    if px > max_pixels {
        return Err(format!(
            "{w}x{h} is {:.1} M pixels, over the limit of {:.1} M",
            px as f64 / 1e6,
            max_pixels as f64 / 1e6
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("seafrost-limits-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d.join(name)
    }

    #[test]
    fn devices_folders_and_fifos_are_refused_without_reading() {
        let e = read_file(Path::new("/dev/zero"), FileKind::Scene).unwrap_err();
        assert_eq!(e.to_string(), "is a device, not a regular file");
        let e = read_file(&std::env::temp_dir(), FileKind::Look).unwrap_err();
        assert_eq!(e.to_string(), "is a folder, not a regular file");
        #[cfg(unix)]
        {
            let fifo = tmp("fifo");
            let _ = std::fs::remove_file(&fifo);
            let ok = std::process::Command::new("mkfifo").arg(&fifo).status();
            if ok.map(|s| s.success()).unwrap_or(false) {
                // Would block for ever if it were opened.
                let e = read_file(&fifo, FileKind::Cube).unwrap_err();
                assert_eq!(e.to_string(), "is a FIFO, not a regular file");
            }
        }
    }

    #[test]
    fn files_over_the_cap_are_refused_naming_the_limit() {
        let p = tmp("big.toml");
        let f = std::fs::File::create(&p).unwrap();
        f.set_len(FileKind::Scene.max_bytes() + 1).unwrap();
        let e = read_file(&p, FileKind::Scene).unwrap_err();
        assert_eq!(
            e.to_string(),
            "is 16.8 MB, over the limit of 16 MiB for scene files"
        );
        std::fs::write(&p, "a = 1\n").unwrap();
        assert_eq!(read_text(&p, FileKind::Scene).unwrap(), "a = 1\n");
    }

    #[test]
    fn text_that_is_not_utf8_gives_its_line_and_column() {
        let e = utf8(b"a = 1\nb = \"x\xffy\"\n".to_vec()).unwrap_err();
        assert_eq!(e.to_string(), "line 2, column 7: not UTF-8 text");
    }

    #[test]
    fn confined_paths_stay_in_the_root() {
        let root = Path::new("/scenes/a");
        let sub = Path::new("/scenes/a/models");
        let c = PathPolicy::Confined;
        assert_eq!(
            resolve(root, root, "tex/x.png", c).unwrap(),
            Path::new("/scenes/a/tex/x.png")
        );
        assert!(resolve(root, sub, "../tex/x.png", c).is_ok());
        for bad in [
            "/etc/passwd",
            "../b/x.png",
            "models/../../x",
            "../../etc/passwd",
        ] {
            let e = resolve(root, root, bad, c).unwrap_err();
            assert!(e.contains("--allow-any-path"), "{bad}: {e}");
        }
        assert!(resolve(root, sub, "../../x", c).is_err());
        assert_eq!(
            resolve(root, root, "/etc/passwd", PathPolicy::Anywhere).unwrap(),
            Path::new("/etc/passwd")
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_link_out_of_the_root_is_refused() {
        let root = tmp("linkroot");
        std::fs::create_dir_all(&root).unwrap();
        let link = root.join("passwd.bin");
        let _ = std::fs::remove_file(&link);
        std::os::unix::fs::symlink("/etc/passwd", &link).unwrap();
        let e = resolve(&root, &root, "passwd.bin", PathPolicy::Confined).unwrap_err();
        assert!(e.contains("through a link"), "{e}");
    }

    #[test]
    fn image_sizes_name_the_limit() {
        assert!(check_image(1920, 1080, MAX_RENDER_PIXELS).is_ok());
        assert_eq!(
            check_image(16384, 9216, MAX_RENDER_PIXELS).unwrap_err(),
            "16384x9216 is 151.0 M pixels, over the limit of 33.2 M"
        );
        assert!(check_image(0, 5, MAX_RENDER_PIXELS).is_err());
        assert!(check_image(65536, 1, MAX_GRADE_PIXELS).is_err());
    }
}
