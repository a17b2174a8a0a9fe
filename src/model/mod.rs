//! Polyhedral models: faces, edges, vertices, validation and import (paper §2.1).
