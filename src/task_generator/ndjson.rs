//! The setpoint stream as NDJSON, cheaply: a segment's `guard` (its CF's principal contacts)
//! and `settle` are the same on every one of its setpoints, so they are rendered once per
//! segment and copied into each line instead of being serialised again on every tick.

use super::{CompliantTask, Guard, Setpoint, Settle};

impl CompliantTask {
    /// Appends the setpoints `from .. from + count` (clipped to the stream) to `buf` as NDJSON,
    /// one line each: byte for byte what `serde_json::to_writer` of each [`Setpoint`] followed
    /// by `\n` writes. Returns the sequence number after the last one written.
    pub fn write_ndjson(
        &self,
        from: u64,
        count: u64,
        buf: &mut Vec<u8>,
    ) -> serde_json::Result<u64> {
        let end = from.saturating_add(count).min(self.setpoint_count());
        if from >= end {
            return Ok(from.max(end));
        }
        // `,"guard":{…},"settle":{…}` of the current (guard, settle) pair.
        let mut fragment: Vec<u8> = Vec::with_capacity(1024);
        let mut rendered: Option<(Option<Guard>, Option<Settle>)> = None;
        for sp in self.setpoints_from(from).take((end - from) as usize) {
            let key = (sp.guard, sp.settle);
            if rendered != Some(key) {
                fragment.clear();
                if let Some(g) = &sp.guard {
                    fragment.extend_from_slice(b",\"guard\":");
                    serde_json::to_writer(&mut fragment, g)?;
                }
                if let Some(s) = &sp.settle {
                    fragment.extend_from_slice(b",\"settle\":");
                    serde_json::to_writer(&mut fragment, s)?;
                }
                rendered = Some(key);
            }
            let bare = Setpoint {
                guard: None,
                settle: None,
                blend: None,
                ..sp
            };
            serde_json::to_writer(&mut *buf, &bare)?;
            // The optional fields come last, in this order (the struct's), each skipped when
            // absent: put them in before the closing brace.
            debug_assert_eq!(buf.last(), Some(&b'}'));
            buf.pop();
            buf.extend_from_slice(&fragment);
            if let Some(b) = &sp.blend {
                buf.extend_from_slice(b",\"blend\":");
                serde_json::to_writer(&mut *buf, b)?;
            }
            buf.extend_from_slice(b"}\n");
        }
        Ok(end)
    }
}
