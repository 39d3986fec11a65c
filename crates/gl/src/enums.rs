//! Typed GL enumerants: one Rust enum per closed set of values a GL parameter accepts, each with
//! `from_gl` (the C ABI's number, `None` for anything else, which the caller reports as
//! GL_INVALID_ENUM) and `to_gl` (for glGet).

use illum_lighting::ColorMaterial;
use illum_raster::fragment::{BlendEquation, BlendFactor, FogMode, LogicOp, StencilOp};
use illum_raster::pipeline::DepthFunc;

use crate::consts::*;

/// Declares an enum whose variants stand for GL enumerants, with `from_gl` and `to_gl`.
macro_rules! gl_enum {
    ($(#[$meta:meta])* pub enum $name:ident { $($(#[$vmeta:meta])* $variant:ident = $value:path),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            /// The value for a GL enumerant, `None` if the enumerant is not one of this set.
            #[must_use]
            pub fn from_gl(value: u32) -> Option<$name> {
                match value {
                    $($value => Some($name::$variant),)+
                    _ => None,
                }
            }

            /// The GL enumerant.
            #[must_use]
            pub fn to_gl(self) -> u32 {
                match self {
                    $($name::$variant => $value),+
                }
            }
        }
    };
}

gl_enum! {
    /// What glBegin draws (GL 2.1 §2.6.1).
    pub enum Primitive {
        /// GL_POINTS.
        Points = GL_POINTS,
        /// GL_LINES: independent segments.
        Lines = GL_LINES,
        /// GL_LINE_LOOP: a closed strip.
        LineLoop = GL_LINE_LOOP,
        /// GL_LINE_STRIP.
        LineStrip = GL_LINE_STRIP,
        /// GL_TRIANGLES: independent triangles.
        Triangles = GL_TRIANGLES,
        /// GL_TRIANGLE_STRIP.
        TriangleStrip = GL_TRIANGLE_STRIP,
        /// GL_TRIANGLE_FAN.
        TriangleFan = GL_TRIANGLE_FAN,
        /// GL_QUADS: independent quadrilaterals.
        Quads = GL_QUADS,
        /// GL_QUAD_STRIP.
        QuadStrip = GL_QUAD_STRIP,
        /// GL_POLYGON: one convex polygon.
        Polygon = GL_POLYGON,
    }
}

gl_enum! {
    /// The matrix stack that matrix commands act on (glMatrixMode).
    pub enum MatrixMode {
        /// GL_MODELVIEW: object to eye coordinates.
        Modelview = GL_MODELVIEW,
        /// GL_PROJECTION: eye to clip coordinates.
        Projection = GL_PROJECTION,
        /// GL_TEXTURE: the active texture unit's texture matrix.
        Texture = GL_TEXTURE,
    }
}

gl_enum! {
    /// A capability switched by glEnable/glDisable and read by glIsEnabled.
    ///
    /// Those marked "remembered only" are accepted and kept, and a draw with one of them on
    /// says on stderr (once) that the feature is not built and records GL_INVALID_OPERATION
    /// (docs/conformance.md lists them).
    pub enum Capability {
        /// GL_LIGHTING.
        Lighting = GL_LIGHTING,
        /// GL_LIGHT0.
        Light0 = GL_LIGHT0,
        /// GL_LIGHT1.
        Light1 = GL_LIGHT1,
        /// GL_LIGHT2.
        Light2 = GL_LIGHT2,
        /// GL_LIGHT3.
        Light3 = GL_LIGHT3,
        /// GL_LIGHT4.
        Light4 = GL_LIGHT4,
        /// GL_LIGHT5.
        Light5 = GL_LIGHT5,
        /// GL_LIGHT6.
        Light6 = GL_LIGHT6,
        /// GL_LIGHT7.
        Light7 = GL_LIGHT7,
        /// GL_COLOR_MATERIAL.
        ColorMaterial = GL_COLOR_MATERIAL,
        /// GL_NORMALIZE.
        Normalize = GL_NORMALIZE,
        /// GL_RESCALE_NORMAL.
        RescaleNormal = GL_RESCALE_NORMAL,
        /// GL_DEPTH_TEST.
        DepthTest = GL_DEPTH_TEST,
        /// GL_CULL_FACE.
        CullFace = GL_CULL_FACE,
        /// GL_BLEND.
        Blend = GL_BLEND,
        /// GL_DITHER (on by default; at 8 bits per channel nothing is dithered, as in llvmpipe).
        Dither = GL_DITHER,
        /// GL_FOG.
        Fog = GL_FOG,
        /// GL_TEXTURE_1D: 1D texturing on the active unit.
        Texture1D = GL_TEXTURE_1D,
        /// GL_TEXTURE_2D: 2D texturing on the active unit.
        Texture2D = GL_TEXTURE_2D,
        /// GL_TEXTURE_3D (GL 1.2): 3D texturing on the active unit.
        Texture3D = GL_TEXTURE_3D,
        /// GL_TEXTURE_CUBE_MAP (GL 1.3): cube map texturing on the active unit.
        TextureCubeMap = GL_TEXTURE_CUBE_MAP,
        /// GL_TEXTURE_GEN_S: generation of s on the active unit.
        TextureGenS = GL_TEXTURE_GEN_S,
        /// GL_TEXTURE_GEN_T.
        TextureGenT = GL_TEXTURE_GEN_T,
        /// GL_TEXTURE_GEN_R.
        TextureGenR = GL_TEXTURE_GEN_R,
        /// GL_TEXTURE_GEN_Q.
        TextureGenQ = GL_TEXTURE_GEN_Q,
        /// GL_LINE_SMOOTH (remembered only).
        LineSmooth = GL_LINE_SMOOTH,
        /// GL_POINT_SMOOTH (remembered only).
        PointSmooth = GL_POINT_SMOOTH,
        /// GL_POLYGON_SMOOTH (remembered only).
        PolygonSmooth = GL_POLYGON_SMOOTH,
        /// GL_POLYGON_OFFSET_FILL (remembered only).
        PolygonOffsetFill = GL_POLYGON_OFFSET_FILL,
        /// GL_POLYGON_OFFSET_LINE (remembered only).
        PolygonOffsetLine = GL_POLYGON_OFFSET_LINE,
        /// GL_POLYGON_OFFSET_POINT (remembered only).
        PolygonOffsetPoint = GL_POLYGON_OFFSET_POINT,
        /// GL_SCISSOR_TEST.
        ScissorTest = GL_SCISSOR_TEST,
        /// GL_STENCIL_TEST.
        StencilTest = GL_STENCIL_TEST,
        /// GL_ALPHA_TEST.
        AlphaTest = GL_ALPHA_TEST,
        /// GL_LINE_STIPPLE (remembered only).
        LineStipple = GL_LINE_STIPPLE,
        /// GL_POLYGON_STIPPLE (remembered only).
        PolygonStipple = GL_POLYGON_STIPPLE,
        /// GL_AUTO_NORMAL (remembered only).
        AutoNormal = GL_AUTO_NORMAL,
        /// GL_COLOR_SUM (GL 1.4): adds the secondary colour of unlit vertices (with lighting on,
        /// GL adds the lit secondary colour whatever this says).
        ColorSum = GL_COLOR_SUM,
        /// GL_COLOR_LOGIC_OP.
        ColorLogicOp = GL_COLOR_LOGIC_OP,
        /// GL_INDEX_LOGIC_OP (colour-index mode only; nothing to do in RGBA mode).
        IndexLogicOp = GL_INDEX_LOGIC_OP,
        /// GL_MULTISAMPLE (on by default; with no multisample buffer, GL_SAMPLE_BUFFERS 0, it
        /// changes nothing, as GL 1.5 §3.2.1 says).
        Multisample = GL_MULTISAMPLE,
        /// GL_SAMPLE_ALPHA_TO_COVERAGE (nothing to do without a multisample buffer, §4.1.3).
        SampleAlphaToCoverage = GL_SAMPLE_ALPHA_TO_COVERAGE,
        /// GL_SAMPLE_ALPHA_TO_ONE (likewise).
        SampleAlphaToOne = GL_SAMPLE_ALPHA_TO_ONE,
        /// GL_SAMPLE_COVERAGE (likewise).
        SampleCoverage = GL_SAMPLE_COVERAGE,
    }
}

impl Capability {
    /// The light index for GL_LIGHTi, `None` for other capabilities.
    #[must_use]
    pub fn light_index(self) -> Option<usize> {
        let gl = self.to_gl();
        (GL_LIGHT0..=GL_LIGHT7).contains(&gl).then(|| (gl - GL_LIGHT0) as usize)
    }
}

gl_enum! {
    /// A client-side vertex array (glEnableClientState).
    pub enum ClientArray {
        /// GL_VERTEX_ARRAY.
        Vertex = GL_VERTEX_ARRAY,
        /// GL_NORMAL_ARRAY.
        Normal = GL_NORMAL_ARRAY,
        /// GL_COLOR_ARRAY.
        Color = GL_COLOR_ARRAY,
        /// GL_TEXTURE_COORD_ARRAY of the client-active texture unit.
        TextureCoord = GL_TEXTURE_COORD_ARRAY,
        /// GL_INDEX_ARRAY (remembered only).
        Index = GL_INDEX_ARRAY,
        /// GL_EDGE_FLAG_ARRAY (remembered only).
        EdgeFlag = GL_EDGE_FLAG_ARRAY,
        /// GL_SECONDARY_COLOR_ARRAY (GL 1.4).
        SecondaryColor = GL_SECONDARY_COLOR_ARRAY,
        /// GL_FOG_COORD_ARRAY (GL 1.4).
        FogCoord = GL_FOG_COORD_ARRAY,
    }
}

gl_enum! {
    /// A light source parameter (glLight, GL 2.1 Table 2.10).
    pub enum LightParam {
        /// GL_AMBIENT, a_cli (4 values).
        Ambient = GL_AMBIENT,
        /// GL_DIFFUSE, d_cli (4 values).
        Diffuse = GL_DIFFUSE,
        /// GL_SPECULAR, s_cli (4 values).
        Specular = GL_SPECULAR,
        /// GL_POSITION, P_pli (4 values, transformed by the modelview at the call).
        Position = GL_POSITION,
        /// GL_SPOT_DIRECTION, s_dli (3 values, transformed by the modelview's upper 3×3).
        SpotDirection = GL_SPOT_DIRECTION,
        /// GL_SPOT_EXPONENT, s_rli in [0, 128].
        SpotExponent = GL_SPOT_EXPONENT,
        /// GL_SPOT_CUTOFF, c_rli in [0, 90] or 180, degrees.
        SpotCutoff = GL_SPOT_CUTOFF,
        /// GL_CONSTANT_ATTENUATION, k0 ≥ 0.
        ConstantAttenuation = GL_CONSTANT_ATTENUATION,
        /// GL_LINEAR_ATTENUATION, k1 ≥ 0.
        LinearAttenuation = GL_LINEAR_ATTENUATION,
        /// GL_QUADRATIC_ATTENUATION, k2 ≥ 0.
        QuadraticAttenuation = GL_QUADRATIC_ATTENUATION,
    }
}

impl LightParam {
    /// How many values the parameter takes.
    #[must_use]
    pub fn n_values(self) -> usize {
        match self {
            LightParam::Ambient | LightParam::Diffuse | LightParam::Specular | LightParam::Position => 4,
            LightParam::SpotDirection => 3,
            _ => 1,
        }
    }
}

gl_enum! {
    /// A lighting-model parameter (glLightModel).
    pub enum LightModelParam {
        /// GL_LIGHT_MODEL_AMBIENT, a_cs (4 values).
        Ambient = GL_LIGHT_MODEL_AMBIENT,
        /// GL_LIGHT_MODEL_LOCAL_VIEWER, v_bs.
        LocalViewer = GL_LIGHT_MODEL_LOCAL_VIEWER,
        /// GL_LIGHT_MODEL_TWO_SIDE, t_bs.
        TwoSide = GL_LIGHT_MODEL_TWO_SIDE,
        /// GL_LIGHT_MODEL_COLOR_CONTROL, c_es: GL_SINGLE_COLOR or GL_SEPARATE_SPECULAR_COLOR.
        ColorControl = GL_LIGHT_MODEL_COLOR_CONTROL,
    }
}

gl_enum! {
    /// A material parameter (glMaterial).
    pub enum MaterialParam {
        /// GL_AMBIENT, a_cm.
        Ambient = GL_AMBIENT,
        /// GL_DIFFUSE, d_cm.
        Diffuse = GL_DIFFUSE,
        /// GL_SPECULAR, s_cm.
        Specular = GL_SPECULAR,
        /// GL_EMISSION, e_cm.
        Emission = GL_EMISSION,
        /// GL_SHININESS, s_rm in [0, 128].
        Shininess = GL_SHININESS,
        /// GL_AMBIENT_AND_DIFFUSE: a_cm and d_cm at once.
        AmbientAndDiffuse = GL_AMBIENT_AND_DIFFUSE,
        /// GL_COLOR_INDEXES (colour-index mode; accepted and ignored in RGBA mode).
        ColorIndexes = GL_COLOR_INDEXES,
    }
}

impl MaterialParam {
    /// How many values the parameter takes.
    #[must_use]
    pub fn n_values(self) -> usize {
        match self {
            MaterialParam::Shininess => 1,
            MaterialParam::ColorIndexes => 3,
            _ => 4,
        }
    }
}

gl_enum! {
    /// Which polygon faces a material or polygon-mode call affects.
    pub enum Face {
        /// GL_FRONT.
        Front = GL_FRONT,
        /// GL_BACK.
        Back = GL_BACK,
        /// GL_FRONT_AND_BACK.
        FrontAndBack = GL_FRONT_AND_BACK,
    }
}

impl Face {
    /// Whether the front (index 0) and back (index 1) faces are included.
    #[must_use]
    pub fn sides(self) -> [bool; 2] {
        match self {
            Face::Front => [true, false],
            Face::Back => [false, true],
            Face::FrontAndBack => [true, true],
        }
    }
}

gl_enum! {
    /// Which material parameters follow the current colour (glColorMaterial).
    pub enum ColorMaterialMode {
        /// GL_EMISSION.
        Emission = GL_EMISSION,
        /// GL_AMBIENT.
        Ambient = GL_AMBIENT,
        /// GL_DIFFUSE.
        Diffuse = GL_DIFFUSE,
        /// GL_SPECULAR.
        Specular = GL_SPECULAR,
        /// GL_AMBIENT_AND_DIFFUSE (the default).
        AmbientAndDiffuse = GL_AMBIENT_AND_DIFFUSE,
    }
}

impl ColorMaterialMode {
    /// The lighting crate's name for the same choice.
    #[must_use]
    pub fn tracking(self) -> ColorMaterial {
        match self {
            ColorMaterialMode::Emission => ColorMaterial::Emission,
            ColorMaterialMode::Ambient => ColorMaterial::Ambient,
            ColorMaterialMode::Diffuse => ColorMaterial::Diffuse,
            ColorMaterialMode::Specular => ColorMaterial::Specular,
            ColorMaterialMode::AmbientAndDiffuse => ColorMaterial::AmbientAndDiffuse,
        }
    }
}

gl_enum! {
    /// glShadeModel.
    pub enum ShadeModel {
        /// GL_FLAT: the provoking vertex's colour for the whole primitive (GL 2.1 §2.14.7).
        Flat = GL_FLAT,
        /// GL_SMOOTH: colours interpolated (Gouraud).
        Smooth = GL_SMOOTH,
    }
}

gl_enum! {
    /// glFrontFace: the winding of front faces in window coordinates.
    pub enum FrontFace {
        /// GL_CW.
        Cw = GL_CW,
        /// GL_CCW (the default).
        Ccw = GL_CCW,
    }
}

gl_enum! {
    /// glPolygonMode: how polygons are rasterized.
    pub enum PolygonMode {
        /// GL_POINT: their vertices as points.
        Point = GL_POINT,
        /// GL_LINE: their edges as lines.
        Line = GL_LINE,
        /// GL_FILL: filled (the default).
        Fill = GL_FILL,
    }
}

gl_enum! {
    /// glNewList's mode.
    pub enum ListMode {
        /// GL_COMPILE: record only.
        Compile = GL_COMPILE,
        /// GL_COMPILE_AND_EXECUTE: record and execute.
        CompileAndExecute = GL_COMPILE_AND_EXECUTE,
    }
}

gl_enum! {
    /// Component types of vertex arrays, index arrays and pixel data.
    pub enum DataType {
        /// GL_BYTE.
        Byte = GL_BYTE,
        /// GL_UNSIGNED_BYTE.
        UnsignedByte = GL_UNSIGNED_BYTE,
        /// GL_SHORT.
        Short = GL_SHORT,
        /// GL_UNSIGNED_SHORT.
        UnsignedShort = GL_UNSIGNED_SHORT,
        /// GL_INT.
        Int = GL_INT,
        /// GL_UNSIGNED_INT.
        UnsignedInt = GL_UNSIGNED_INT,
        /// GL_FLOAT.
        Float = GL_FLOAT,
        /// GL_DOUBLE.
        Double = GL_DOUBLE,
    }
}

impl DataType {
    /// Bytes per component.
    #[must_use]
    pub fn size(self) -> usize {
        match self {
            DataType::Byte | DataType::UnsignedByte => 1,
            DataType::Short | DataType::UnsignedShort => 2,
            DataType::Int | DataType::UnsignedInt | DataType::Float => 4,
            DataType::Double => 8,
        }
    }
}

gl_enum! {
    /// Pixel formats for glReadPixels.
    pub enum PixelFormat {
        /// GL_RED.
        Red = GL_RED,
        /// GL_GREEN.
        Green = GL_GREEN,
        /// GL_BLUE.
        Blue = GL_BLUE,
        /// GL_ALPHA.
        Alpha = GL_ALPHA,
        /// GL_RGB.
        Rgb = GL_RGB,
        /// GL_RGBA.
        Rgba = GL_RGBA,
        /// GL_BGR.
        Bgr = GL_BGR,
        /// GL_BGRA.
        Bgra = GL_BGRA,
        /// GL_LUMINANCE.
        Luminance = GL_LUMINANCE,
        /// GL_LUMINANCE_ALPHA.
        LuminanceAlpha = GL_LUMINANCE_ALPHA,
        /// GL_DEPTH_COMPONENT.
        DepthComponent = GL_DEPTH_COMPONENT,
        /// GL_STENCIL_INDEX.
        StencilIndex = GL_STENCIL_INDEX,
    }
}

gl_enum! {
    /// Buffer-object binding points (glBindBuffer).
    pub enum BufferTarget {
        /// GL_ARRAY_BUFFER: vertex data.
        Array = GL_ARRAY_BUFFER,
        /// GL_ELEMENT_ARRAY_BUFFER: indices.
        ElementArray = GL_ELEMENT_ARRAY_BUFFER,
    }
}

gl_enum! {
    /// glGetString's names.
    pub enum StringName {
        /// GL_VENDOR.
        Vendor = GL_VENDOR,
        /// GL_RENDERER.
        Renderer = GL_RENDERER,
        /// GL_VERSION.
        Version = GL_VERSION,
        /// GL_EXTENSIONS.
        Extensions = GL_EXTENSIONS,
    }
}

gl_enum! {
    /// glRenderMode.
    pub enum RenderMode {
        /// GL_RENDER: primitives are rasterized (the default).
        Render = GL_RENDER,
        /// GL_FEEDBACK: primitives are reported to the feedback buffer instead.
        Feedback = GL_FEEDBACK,
        /// GL_SELECT: accepted; nothing is drawn and no hits are recorded.
        Select = GL_SELECT,
    }
}

gl_enum! {
    /// What feedback mode reports per vertex (glFeedbackBuffer).
    pub enum FeedbackType {
        /// GL_2D: window x, y.
        TwoD = GL_2D,
        /// GL_3D: window x, y, z.
        ThreeD = GL_3D,
        /// GL_3D_COLOR: window x, y, z and RGBA.
        ThreeDColor = GL_3D_COLOR,
        /// GL_3D_COLOR_TEXTURE: and texture coordinates (0, 0, 0, 1 here).
        ThreeDColorTexture = GL_3D_COLOR_TEXTURE,
        /// GL_4D_COLOR_TEXTURE: window x, y, z, w, RGBA and texture coordinates.
        FourDColorTexture = GL_4D_COLOR_TEXTURE,
    }
}

/// glDepthFunc's comparison for a GL enumerant.
#[must_use]
pub fn depth_func_from_gl(value: u32) -> Option<DepthFunc> {
    Some(match value {
        GL_NEVER => DepthFunc::Never,
        GL_LESS => DepthFunc::Less,
        GL_EQUAL => DepthFunc::Equal,
        GL_LEQUAL => DepthFunc::LessEqual,
        GL_GREATER => DepthFunc::Greater,
        GL_NOTEQUAL => DepthFunc::NotEqual,
        GL_GEQUAL => DepthFunc::GreaterEqual,
        GL_ALWAYS => DepthFunc::Always,
        _ => return None,
    })
}

/// The GL enumerant of a depth comparison.
#[must_use]
pub fn depth_func_to_gl(func: DepthFunc) -> u32 {
    match func {
        DepthFunc::Never => GL_NEVER,
        DepthFunc::Less => GL_LESS,
        DepthFunc::Equal => GL_EQUAL,
        DepthFunc::LessEqual => GL_LEQUAL,
        DepthFunc::Greater => GL_GREATER,
        DepthFunc::NotEqual => GL_NOTEQUAL,
        DepthFunc::GreaterEqual => GL_GEQUAL,
        DepthFunc::Always => GL_ALWAYS,
    }
}

/// Declares `from_gl` and `to_gl` functions for an enum of another crate.
macro_rules! gl_map {
    ($(#[$meta:meta])* $ty:ident, $from:ident, $to:ident { $($variant:ident = $value:path),+ $(,)? }) => {
        $(#[$meta])*
        #[must_use]
        pub fn $from(value: u32) -> Option<$ty> {
            match value {
                $($value => Some($ty::$variant),)+
                _ => None,
            }
        }

        /// The GL enumerant.
        #[must_use]
        pub fn $to(v: $ty) -> u32 {
            match v {
                $($ty::$variant => $value),+
            }
        }
    };
}

gl_map! {
    /// A blend factor for a GL enumerant (glBlendFunc, glBlendFuncSeparate).
    BlendFactor, blend_factor_from_gl, blend_factor_to_gl {
        Zero = GL_ZERO,
        One = GL_ONE,
        SrcColor = GL_SRC_COLOR,
        OneMinusSrcColor = GL_ONE_MINUS_SRC_COLOR,
        DstColor = GL_DST_COLOR,
        OneMinusDstColor = GL_ONE_MINUS_DST_COLOR,
        SrcAlpha = GL_SRC_ALPHA,
        OneMinusSrcAlpha = GL_ONE_MINUS_SRC_ALPHA,
        DstAlpha = GL_DST_ALPHA,
        OneMinusDstAlpha = GL_ONE_MINUS_DST_ALPHA,
        ConstantColor = GL_CONSTANT_COLOR,
        OneMinusConstantColor = GL_ONE_MINUS_CONSTANT_COLOR,
        ConstantAlpha = GL_CONSTANT_ALPHA,
        OneMinusConstantAlpha = GL_ONE_MINUS_CONSTANT_ALPHA,
        SrcAlphaSaturate = GL_SRC_ALPHA_SATURATE,
    }
}

gl_map! {
    /// A blend equation for a GL enumerant (glBlendEquation).
    BlendEquation, blend_equation_from_gl, blend_equation_to_gl {
        Add = GL_FUNC_ADD,
        Subtract = GL_FUNC_SUBTRACT,
        ReverseSubtract = GL_FUNC_REVERSE_SUBTRACT,
        Min = GL_MIN,
        Max = GL_MAX,
    }
}

gl_map! {
    /// A stencil operation for a GL enumerant (glStencilOp).
    StencilOp, stencil_op_from_gl, stencil_op_to_gl {
        Keep = GL_KEEP,
        Zero = GL_ZERO,
        Replace = GL_REPLACE,
        Incr = GL_INCR,
        Decr = GL_DECR,
        Invert = GL_INVERT,
        IncrWrap = GL_INCR_WRAP,
        DecrWrap = GL_DECR_WRAP,
    }
}

gl_map! {
    /// A logic operation for a GL enumerant (glLogicOp).
    LogicOp, logic_op_from_gl, logic_op_to_gl {
        Clear = GL_CLEAR,
        And = GL_AND,
        AndReverse = GL_AND_REVERSE,
        Copy = GL_COPY,
        AndInverted = GL_AND_INVERTED,
        Noop = GL_NOOP,
        Xor = GL_XOR,
        Or = GL_OR,
        Nor = GL_NOR,
        Equiv = GL_EQUIV,
        Invert = GL_INVERT,
        OrReverse = GL_OR_REVERSE,
        CopyInverted = GL_COPY_INVERTED,
        OrInverted = GL_OR_INVERTED,
        Nand = GL_NAND,
        Set = GL_SET,
    }
}

gl_map! {
    /// A fog equation for a GL enumerant (glFog's GL_FOG_MODE, GL 1.5 §3.10).
    FogMode, fog_mode_from_gl, fog_mode_to_gl {
        Linear = GL_LINEAR,
        Exp = GL_EXP,
        Exp2 = GL_EXP2,
    }
}

gl_enum! {
    /// glFog's GL_FOG_COORD_SRC (GL 1.4): where the fog coordinate c comes from.
    pub enum FogCoordSource {
        /// GL_FOG_COORD: the vertices' fog coordinates (glFogCoord, the fog coordinate array).
        FogCoord = GL_FOG_COORD,
        /// GL_FRAGMENT_DEPTH: the eye-space distance (the default).
        FragmentDepth = GL_FRAGMENT_DEPTH,
    }
}

gl_enum! {
    /// glHint's targets (GL 1.5 §5.6).
    pub enum HintTarget {
        /// GL_PERSPECTIVE_CORRECTION_HINT.
        PerspectiveCorrection = GL_PERSPECTIVE_CORRECTION_HINT,
        /// GL_POINT_SMOOTH_HINT.
        PointSmooth = GL_POINT_SMOOTH_HINT,
        /// GL_LINE_SMOOTH_HINT.
        LineSmooth = GL_LINE_SMOOTH_HINT,
        /// GL_POLYGON_SMOOTH_HINT.
        PolygonSmooth = GL_POLYGON_SMOOTH_HINT,
        /// GL_FOG_HINT.
        Fog = GL_FOG_HINT,
        /// GL_GENERATE_MIPMAP_HINT (GL 1.4).
        GenerateMipmap = GL_GENERATE_MIPMAP_HINT,
        /// GL_TEXTURE_COMPRESSION_HINT (GL 1.3).
        TextureCompression = GL_TEXTURE_COMPRESSION_HINT,
    }
}

impl HintTarget {
    /// Every target, in the order of [`HintTarget::index`].
    pub const ALL: [HintTarget; 7] = [
        HintTarget::PerspectiveCorrection,
        HintTarget::PointSmooth,
        HintTarget::LineSmooth,
        HintTarget::PolygonSmooth,
        HintTarget::Fog,
        HintTarget::GenerateMipmap,
        HintTarget::TextureCompression,
    ];

    /// The target's slot in a table of hints.
    #[must_use]
    pub fn index(self) -> usize {
        HintTarget::ALL.iter().position(|&t| t == self).unwrap_or(0)
    }
}

gl_enum! {
    /// glHint's modes.
    pub enum HintMode {
        /// GL_DONT_CARE (every hint's initial value).
        DontCare = GL_DONT_CARE,
        /// GL_FASTEST.
        Fastest = GL_FASTEST,
        /// GL_NICEST.
        Nicest = GL_NICEST,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumerants_round_trip_and_strangers_are_rejected() {
        for v in [GL_POINTS, GL_QUADS, GL_POLYGON] {
            assert_eq!(Primitive::from_gl(v).map(Primitive::to_gl), Some(v));
        }
        assert_eq!(Primitive::from_gl(0x000A), None);
        assert_eq!(Capability::from_gl(GL_LIGHT0 + 3), Some(Capability::Light3));
        assert_eq!(Capability::Light3.light_index(), Some(3));
        assert_eq!(Capability::Lighting.light_index(), None);
        assert_eq!(Capability::from_gl(GL_LIGHT0 + 8), None);
        for v in GL_NEVER..=GL_ALWAYS {
            assert_eq!(depth_func_from_gl(v).map(depth_func_to_gl), Some(v));
        }
        for v in GL_CLEAR..=GL_SET {
            assert_eq!(logic_op_from_gl(v).map(logic_op_to_gl), Some(v));
        }
        for v in [GL_ZERO, GL_ONE, GL_SRC_ALPHA_SATURATE, GL_ONE_MINUS_CONSTANT_ALPHA] {
            assert_eq!(blend_factor_from_gl(v).map(blend_factor_to_gl), Some(v));
        }
        assert_eq!(blend_factor_from_gl(0x309), None);
        assert_eq!(stencil_op_from_gl(GL_INCR_WRAP), Some(StencilOp::IncrWrap));
        assert_eq!(blend_equation_from_gl(0x8009), None, "GL_BLEND_EQUATION is a query, not a mode");
    }
}
