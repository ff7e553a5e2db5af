//! Reading XML into serde-derived structs (quick-xml's deserializer: local names, unknown elements and
//! attributes ignored), with errors that say near which line malformed XML breaks.

use quick_xml::events::Event;
use quick_xml::Reader;
use serde::de::DeserializeOwned;

use crate::error::{fail, Result};

/// The 1-based line of byte offset `position` in `xml`.
fn line_at(xml: &str, position: u64) -> usize {
    let end = (position as usize).min(xml.len());
    xml.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() + 1
}

/// Reads `xml` event by event until it breaks: the error and the line of the event where it broke.
fn first_syntax_error(xml: &str) -> Option<(usize, quick_xml::Error)> {
    let mut reader = Reader::from_str(xml);
    loop {
        let position = reader.buffer_position();
        match reader.read_event() {
            Err(e) => return Some((line_at(xml, position), e)),
            Ok(Event::Eof) => return None,
            Ok(_) => {}
        }
    }
}

/// The local name of the document's root element, or `None` for a document without one.
pub fn root_element(xml: &str) -> Result<Option<String>> {
    let mut reader = Reader::from_str(xml);
    loop {
        let position = reader.buffer_position();
        match reader.read_event() {
            Ok(Event::Start(e)) | Ok(Event::Empty(e)) => return Ok(Some(e.local_name().as_ref().to_owned())),
            Ok(Event::Eof) => return Ok(None),
            Ok(_) => {}
            Err(e) => return Err(fail!("malformed XML near line {}: {e}", line_at(xml, position))),
        }
    }
}

/// Deserializes `xml`; malformed XML is reported with the line where it breaks.
pub fn from_xml<T: DeserializeOwned>(xml: &str) -> Result<T> {
    quick_xml::de::from_str(xml).map_err(|e| match first_syntax_error(xml) {
        Some((line, syntax)) => fail!("malformed XML near line {line}: {syntax}"),
        None => fail!("{e}"),
    })
}
