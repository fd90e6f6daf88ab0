//! The texture formats of the frame's targets, at the bottom of the layers so that every pass
//! can name them, and the checks of the textures a caller gives a pass ([`TextureError`]).

/// The scene's linear HDR colour.
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Reversed-z depth with an infinite far plane.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// World normal (xyz) and roughness (w), written by the prepass.
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Object id (0 = sky), written by the prepass.
pub const ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// Screen-space velocity, written by the prepass.
pub const VELOCITY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rg16Float;
/// Display-referred output (sRGB-encoded values stored as plain unorm, as graded).
pub const OUTPUT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The tonemapped image before grading (display-referred values, kept at 16 bits so that the
/// grade does not band).
pub const LDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Shadow maps (sun cascades and point-light cube faces).
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A texture (or a format) that a pass cannot use, found before anything is created or
/// recorded: the pass returns this instead of causing a wgpu validation error.
///
/// The format checked is the texture's ([`wgpu::Texture::format`]): wgpu does not say which
/// format a view was made with, so a view that reinterprets its texture's format (through
/// `view_formats`) is judged by the texture's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TextureError {
    /// The format is not one the pass accepts; `accepts` says which are.
    #[error("{pass}: the {role} is {format:?}, but {pass} takes {accepts}")]
    Format {
        pass: &'static str,
        role: &'static str,
        format: wgpu::TextureFormat,
        accepts: String,
    },
    /// The texture was made without a usage the pass needs.
    #[error("{pass}: the {role} texture needs usage {needs:?}, it was made with {has:?}")]
    Usage {
        pass: &'static str,
        role: &'static str,
        needs: wgpu::TextureUsages,
        has: wgpu::TextureUsages,
    },
    /// Not a single-sampled 2D texture, or not the size the pass needs.
    #[error("{pass}: the {role} texture must be {want}, it is {got}")]
    Shape {
        pass: &'static str,
        role: &'static str,
        want: String,
        got: String,
    },
}

/// What a pass accepts for one of its textures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Accepts {
    /// This format only.
    Exactly(wgpu::TextureFormat),
    /// A colour format that shaders read as float; `filtered`: through a filtering sampler
    /// (so 32-bit float formats need `FLOAT32_FILTERABLE`); `srgb`: sRGB formats too.
    Float { filtered: bool, srgb: bool },
    /// A colour format that a fragment shader's `vec4<f32>` can be rendered into; `srgb`:
    /// sRGB formats too (else the pass writes display-encoded values itself).
    Target { srgb: bool },
}

impl Accepts {
    /// Whether `f` is accepted on a device with `features`, given what the device can do
    /// with `f` ([`Check::format_features`]).
    pub(crate) fn allows(
        self,
        f: wgpu::TextureFormat,
        features: wgpu::Features,
        can: wgpu::TextureFormatFeatures,
    ) -> bool {
        // Filtering needs both: the binding's sample type (32-bit floats only with
        // FLOAT32_FILTERABLE) and the format's own capability.
        let filterable = can
            .flags
            .contains(wgpu::TextureFormatFeatureFlags::FILTERABLE);
        let float = |filtered: bool| match f.sample_type(None, Some(features)) {
            Some(wgpu::TextureSampleType::Float {
                filterable: sampled,
            }) => !filtered || (sampled && filterable),
            _ => false,
        };
        let colour = f.has_color_aspect() && !f.is_depth_stencil_format();
        match self {
            Accepts::Exactly(want) => f == want,
            Accepts::Float { filtered, srgb } => {
                colour && float(filtered) && (srgb || !f.is_srgb())
            }
            Accepts::Target { srgb } => {
                colour
                    && float(false)
                    && (srgb || !f.is_srgb())
                    && can
                        .allowed_usages
                        .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
            }
        }
    }

    /// In words, for [`TextureError::Format`].
    pub(crate) fn describe(self) -> String {
        let srgb = |ok: bool| {
            if ok {
                ", sRGB formats too"
            } else {
                ", not an sRGB one (the values are display-encoded already)"
            }
        };
        match self {
            Accepts::Exactly(f) => format!("{f:?} only"),
            Accepts::Float {
                filtered: true,
                srgb: s,
            } => format!(
                "a colour format sampled as filterable float (Rgba16Float, Rgba8Unorm, \
                 Rg11b10Ufloat, ...; Rgba32Float with the FLOAT32_FILTERABLE feature){}",
                srgb(s)
            ),
            Accepts::Float {
                filtered: false,
                srgb: s,
            } => format!(
                "a colour format read as float (Rgba16Float, Rgba32Float, Rgba8Unorm, ...){}",
                srgb(s)
            ),
            Accepts::Target { srgb: s } => format!(
                "a renderable float colour format (Rgba8Unorm, Bgra8Unorm, Rgba16Float, ...){}",
                srgb(s)
            ),
        }
    }
}

/// The checks of one pass's textures, named after the pass in every error.
pub(crate) struct Check {
    pass: &'static str,
    features: wgpu::Features,
    adapter: wgpu::Adapter,
}

impl Check {
    pub(crate) fn new(gpu: &super::Gpu, pass: &'static str) -> Check {
        Check {
            pass,
            features: gpu.device.features(),
            adapter: gpu.adapter.clone(),
        }
    }

    /// What the device can do with `f`, as wgpu decides it: WebGPU's guarantees for the
    /// device's features, or the adapter's own answer on a downlevel adapter (llvmpipe on GL
    /// cannot render into `Rgba32Float`) or with `TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES`.
    fn format_features(&self, f: wgpu::TextureFormat) -> wgpu::TextureFormatFeatures {
        let webgpu = self
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::WEBGPU_TEXTURE_FORMAT_SUPPORT);
        let specific = wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES;
        if !webgpu || self.features.contains(specific) {
            self.adapter.get_texture_format_features(f)
        } else {
            f.guaranteed_format_features(self.features)
        }
    }

    /// `format` (a pass's target format, given when it is made) is one `accepts` allows.
    pub(crate) fn format(
        &self,
        role: &'static str,
        format: wgpu::TextureFormat,
        accepts: Accepts,
    ) -> Result<(), TextureError> {
        if accepts.allows(format, self.features, self.format_features(format)) {
            Ok(())
        } else {
            Err(TextureError::Format {
                pass: self.pass,
                role,
                format,
                accepts: accepts.describe(),
            })
        }
    }

    fn shape(&self, role: &'static str, t: &wgpu::Texture) -> Result<(), TextureError> {
        if t.dimension() != wgpu::TextureDimension::D2 || t.sample_count() != 1 {
            return Err(TextureError::Shape {
                pass: self.pass,
                role,
                want: "a single-sampled 2D texture".into(),
                got: format!("{:?} with {} samples", t.dimension(), t.sample_count()),
            });
        }
        Ok(())
    }

    fn usage(
        &self,
        role: &'static str,
        t: &wgpu::Texture,
        needs: wgpu::TextureUsages,
    ) -> Result<(), TextureError> {
        if !t.usage().contains(needs) {
            return Err(TextureError::Usage {
                pass: self.pass,
                role,
                needs,
                has: t.usage(),
            });
        }
        Ok(())
    }

    /// A texture the pass reads (`TEXTURE_BINDING`), of a format `accepts` allows.
    pub(crate) fn input(
        &self,
        role: &'static str,
        view: &wgpu::TextureView,
        accepts: Accepts,
    ) -> Result<(), TextureError> {
        let t = view.texture();
        self.format(role, t.format(), accepts)?;
        self.shape(role, t)?;
        self.usage(role, t, wgpu::TextureUsages::TEXTURE_BINDING)
    }

    /// A texture the pass renders into (`RENDER_ATTACHMENT`), of the format its pipeline was
    /// made for.
    pub(crate) fn target(
        &self,
        role: &'static str,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) -> Result<(), TextureError> {
        let t = view.texture();
        if t.format() != format {
            return Err(TextureError::Format {
                pass: self.pass,
                role,
                format: t.format(),
                accepts: format!("{format:?}, the format it was made for"),
            });
        }
        self.shape(role, t)?;
        self.usage(role, t, wgpu::TextureUsages::RENDER_ATTACHMENT)
    }

    /// The texture is `want` (width, height) pixels.
    pub(crate) fn size(
        &self,
        role: &'static str,
        view: &wgpu::TextureView,
        want: (u32, u32),
    ) -> Result<(), TextureError> {
        let t = view.texture();
        if (t.width(), t.height()) != want {
            return Err(TextureError::Shape {
                pass: self.pass,
                role,
                want: format!("{}x{}", want.0, want.1),
                got: format!("{}x{}", t.width(), t.height()),
            });
        }
        Ok(())
    }
}
