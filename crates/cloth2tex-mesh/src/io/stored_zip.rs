//! The zip archive a USDZ package is: every file stored uncompressed and
//! starting at a multiple of 64 bytes, so a reader can map it in place.

/// Where each file's data starts in the archive, in bytes.
pub const ALIGNMENT: usize = 64;

/// ID of the extra field that pads a local header up to the alignment.
const PADDING_FIELD: u16 = 0x1986;

/// An archive of `files` (name, bytes), in order, stored and aligned to
/// [`ALIGNMENT`]; dated 1980-01-01 so that the same files give the same bytes.
pub fn archive(files: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut directory = Vec::new();
    for (name, data) in files {
        let offset = out.len();
        let crc = crc32fast::hash(data);
        // The padding field needs 4 bytes of its own header.
        let mut pad = (ALIGNMENT - (offset + 30 + name.len()) % ALIGNMENT) % ALIGNMENT;
        if pad > 0 && pad < 4 {
            pad += ALIGNMENT;
        }
        let common = |v: &mut Vec<u8>| {
            put16(v, 10); // version needed: 1.0 (stored)
            put16(v, 0); // flags
            put16(v, 0); // method: stored
            put16(v, 0); // time 00:00
            put16(v, 0x21); // date 1980-01-01
            put32(v, crc);
            put32(v, data.len() as u32);
            put32(v, data.len() as u32);
            put16(v, name.len() as u16);
        };
        put32(&mut out, 0x0403_4b50);
        common(&mut out);
        put16(&mut out, pad as u16);
        out.extend_from_slice(name.as_bytes());
        if pad > 0 {
            put16(&mut out, PADDING_FIELD);
            put16(&mut out, (pad - 4) as u16);
            out.resize(out.len() + pad - 4, 0);
        }
        debug_assert_eq!(out.len() % ALIGNMENT, 0);
        out.extend_from_slice(data);

        put32(&mut directory, 0x0201_4b50);
        put16(&mut directory, 20); // made by: version 2.0
        common(&mut directory);
        directory.extend_from_slice(&[0; 12]); // extra, comment, disk, attributes: none
        put32(&mut directory, offset as u32);
        directory.extend_from_slice(name.as_bytes());
    }
    let start = out.len();
    out.extend_from_slice(&directory);
    put32(&mut out, 0x0605_4b50);
    put32(&mut out, 0); // this disk, the directory's disk
    put16(&mut out, files.len() as u16);
    put16(&mut out, files.len() as u16);
    put32(&mut out, directory.len() as u32);
    put32(&mut out, start as u32);
    put16(&mut out, 0); // no comment
    out
}

fn put16(v: &mut Vec<u8>, x: u16) {
    v.extend_from_slice(&x.to_le_bytes());
}

fn put32(v: &mut Vec<u8>, x: u32) {
    v.extend_from_slice(&x.to_le_bytes());
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u16_at(b: &[u8], i: usize) -> usize {
        u16::from_le_bytes([b[i], b[i + 1]]) as usize
    }

    fn u32_at(b: &[u8], i: usize) -> usize {
        u32::from_le_bytes(b[i..i + 4].try_into().unwrap()) as usize
    }

    /// Reads the archive back through its central directory: names, data
    /// offsets (aligned), sizes and CRCs as written.
    #[test]
    fn files_read_back_aligned_through_the_directory() {
        let names = ["a.usda", "texture.png", "x"];
        let datas: Vec<Vec<u8>> = (0..3).map(|i| (0..(17 + 50 * i)).map(|j| (j * 7 + i) as u8).collect()).collect();
        let files: Vec<(&str, &[u8])> = names.iter().zip(&datas).map(|(n, d)| (*n, d.as_slice())).collect();
        let zip = archive(&files);
        let end = zip.len() - 22;
        assert_eq!(u32_at(&zip, end), 0x0605_4b50);
        assert_eq!(u16_at(&zip, end + 10), 3);
        let mut at = u32_at(&zip, end + 16);
        for (name, data) in names.iter().zip(&datas) {
            assert_eq!(u32_at(&zip, at), 0x0201_4b50);
            let (crc, size, name_len, local) = (u32_at(&zip, at + 16), u32_at(&zip, at + 24), u16_at(&zip, at + 28), u32_at(&zip, at + 42));
            assert_eq!(&zip[at + 46..at + 46 + name_len], name.as_bytes());
            assert_eq!(u16_at(&zip, local + 8), 0, "stored");
            let start = local + 30 + u16_at(&zip, local + 26) + u16_at(&zip, local + 28);
            assert_eq!(start % ALIGNMENT, 0, "{name} starts at {start}");
            assert_eq!(&zip[start..start + size], data.as_slice());
            assert_eq!(crc, crc32fast::hash(data) as usize);
            at += 46 + name_len;
        }
        assert_eq!(archive(&files), zip, "the same files give the same bytes");
    }
}
