//! GL's error codes (GL 2.1 §2.5): a command that fails records one and changes nothing else;
//! glGetError returns the first recorded code and clears it.

use crate::consts::*;

/// An error a GL command records for glGetError.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, thiserror::Error)]
pub enum GlError {
    /// GL_INVALID_ENUM: an enumerant outside the set the parameter accepts.
    #[error("GL_INVALID_ENUM: an enumerant argument is out of range")]
    InvalidEnum,
    /// GL_INVALID_VALUE: a numeric argument out of range (shininess 129, spot cutoff 91,
    /// negative attenuation, a negative count or size).
    #[error("GL_INVALID_VALUE: a numeric argument is out of range")]
    InvalidValue,
    /// GL_INVALID_OPERATION: the command is not allowed in the current state (most commands
    /// between glBegin and glEnd, glEnd without glBegin, glEndList without glNewList).
    #[error("GL_INVALID_OPERATION: the command is not allowed in the current state")]
    InvalidOperation,
    /// GL_STACK_OVERFLOW: glPushMatrix on a full stack, or display lists nested too deep.
    #[error("GL_STACK_OVERFLOW: a stack would exceed its maximum depth")]
    StackOverflow,
    /// GL_STACK_UNDERFLOW: glPopMatrix with one matrix on the stack.
    #[error("GL_STACK_UNDERFLOW: a stack would become empty")]
    StackUnderflow,
    /// GL_OUT_OF_MEMORY: a request too large to satisfy (a buffer object or framebuffer).
    #[error("GL_OUT_OF_MEMORY: not enough memory for the command")]
    OutOfMemory,
}

impl GlError {
    /// The enumerant glGetError returns.
    #[must_use]
    pub fn code(self) -> u32 {
        match self {
            GlError::InvalidEnum => GL_INVALID_ENUM,
            GlError::InvalidValue => GL_INVALID_VALUE,
            GlError::InvalidOperation => GL_INVALID_OPERATION,
            GlError::StackOverflow => GL_STACK_OVERFLOW,
            GlError::StackUnderflow => GL_STACK_UNDERFLOW,
            GlError::OutOfMemory => GL_OUT_OF_MEMORY,
        }
    }
}

/// A command's outcome: `Err` is recorded for glGetError by the context.
pub(crate) type GlResult<T = ()> = Result<T, GlError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_gl_enumerants() {
        assert_eq!(GlError::InvalidEnum.code(), 0x0500);
        assert_eq!(GlError::InvalidValue.code(), 0x0501);
        assert_eq!(GlError::InvalidOperation.code(), 0x0502);
        assert_eq!(GlError::OutOfMemory.code(), 0x0505);
    }
}
