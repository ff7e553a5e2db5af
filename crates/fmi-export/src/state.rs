//! Serialized FMU states: a little-endian byte format with a magic, the GUID of the FMU that wrote it and a
//! checksum, so a buffer from another FMU, a truncated one or a corrupted one is rejected with a reason.

use super::instance::{states, Snapshot};
use super::variables::{Value, Values, Variable};
use super::{Definition, Model};

const MAGIC: &[u8; 8] = b"CRFMU2S\x02";

fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x100000001b3))
}

pub fn serialize<M: Model>(definition: &Definition<M>, snapshot: &Snapshot<M>) -> Vec<u8> {
    let mut out = Vec::with_capacity(256);
    out.extend_from_slice(MAGIC);
    let guid = definition.guid();
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&snapshot.state.to_le_bytes());
    let flags = snapshot.outputs_stale as u8
        | (snapshot.model_stale as u8) << 1
        | (snapshot.stop_time.is_some() as u8) << 2
        | (snapshot.model.is_some() as u8) << 3;
    out.push(flags);
    for t in [snapshot.time, snapshot.start_time, snapshot.stop_time.unwrap_or(0.0), snapshot.last_successful_time] {
        out.extend_from_slice(&t.to_le_bytes());
    }
    out.extend_from_slice(&(snapshot.values.len() as u32).to_le_bytes());
    for vr in 0..snapshot.values.len() {
        snapshot.values.with_value(vr, |v| match v {
            Value::Real(x) => {
                out.push(0);
                out.extend_from_slice(&x.to_le_bytes());
            }
            Value::Integer(i) => {
                out.push(1);
                out.extend_from_slice(&i.to_le_bytes());
            }
            Value::Boolean(b) => {
                out.push(2);
                out.push(*b as u8);
            }
            Value::String(s) => {
                out.push(3);
                out.extend_from_slice(&(s.len() as u32).to_le_bytes());
                out.extend_from_slice(s.as_bytes());
            }
            Value::Int64(i) => {
                out.push(4);
                out.extend_from_slice(&i.to_le_bytes());
            }
            Value::UInt64(u) => {
                out.push(5);
                out.extend_from_slice(&u.to_le_bytes());
            }
        });
    }
    let mut model_state = vec![];
    if let Some(m) = &snapshot.model {
        m.save_state(&mut model_state);
    }
    out.extend_from_slice(&(model_state.len() as u32).to_le_bytes());
    for x in model_state {
        out.extend_from_slice(&x.to_le_bytes());
    }
    let sum = fnv64(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| format!("serialized state is truncated: needs more than {} bytes", self.bytes.len()))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u16(&mut self) -> Result<u16, String> {
        Ok(u16::from_le_bytes(self.take(2)?.try_into().expect("2 bytes")))
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")))
    }
    fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }
}

pub fn deserialize<M: Model>(definition: &Definition<M>, bytes: &[u8]) -> Result<Snapshot<M>, String> {
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err("the buffer is not a serialized state of this FMU (wrong magic or too short)".into());
    }
    let (payload, sum) = bytes.split_at(bytes.len() - 8);
    if fnv64(payload) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
        return Err(format!(
            "the serialized state is corrupt or has the wrong size ({} bytes): checksum mismatch",
            bytes.len()
        ));
    }
    let mut r = Reader { bytes: payload, at: MAGIC.len() };
    let guid_len = r.u32()? as usize;
    let guid = r.take(guid_len)?;
    if guid != definition.guid().as_bytes() {
        return Err(format!(
            "the serialized state was written by another FMU (GUID {}), not {}",
            String::from_utf8_lossy(guid),
            definition.guid()
        ));
    }
    let state = r.u16()?;
    if state.count_ones() != 1 || state & states::ANY_BUT_FATAL == 0 {
        return Err(format!("the serialized state has an invalid state-machine state {state:#x}"));
    }
    let flags = r.u8()?;
    let (time, start_time, stop, last_successful_time) = (r.f64()?, r.f64()?, r.f64()?, r.f64()?);
    let table: &[Variable] = &definition.table;
    let count = r.u32()? as usize;
    if count != table.len() {
        return Err(format!("the serialized state has {count} variables, this FMU has {}", table.len()));
    }
    let mut values = Values::from_starts(table);
    for (vr, v) in table.iter().enumerate() {
        let value = match r.u8()? {
            0 => Value::Real(r.f64()?),
            1 => Value::Integer(r.u32()? as i32),
            2 => Value::Boolean(r.u8()? != 0),
            3 => {
                let n = r.u32()? as usize;
                Value::String(
                    String::from_utf8(r.take(n)?.to_vec())
                        .map_err(|_| "a string in the serialized state is not UTF-8")?,
                )
            }
            4 => Value::Int64(r.u64()? as i64),
            5 => Value::UInt64(r.u64()?),
            tag => return Err(format!("the serialized state has an unknown value tag {tag}")),
        };
        if value.var_type() != v.var_type() {
            return Err(format!(
                "the serialized value of {} is {}, not {}",
                v.name,
                value.var_type().name(),
                v.var_type().name()
            ));
        }
        values.store(vr, value);
    }
    let n = r.u32()? as usize;
    let mut model_state = Vec::with_capacity(n.min(payload.len() / 8));
    for _ in 0..n {
        model_state.push(r.f64()?);
    }
    if r.at != payload.len() {
        return Err(format!("the serialized state has {} bytes left over", payload.len() - r.at));
    }
    let model = if flags & 8 != 0 {
        let mut m = M::build(&values, &definition.vars)?;
        m.load_state(&model_state)?;
        Some(m)
    } else {
        None
    };
    Ok(Snapshot {
        state,
        values,
        model,
        outputs_stale: flags & 1 != 0,
        derivatives_stale: true,
        model_stale: flags & 2 != 0,
        time,
        start_time,
        stop_time: (flags & 4 != 0).then_some(stop),
        last_successful_time,
    })
}
