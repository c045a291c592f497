fn main() {
    let a: Vec<u32> = std::env::args().skip(3).map(|s| s.parse().unwrap()).collect();
    let img = image::open(std::env::args().nth(1).unwrap()).unwrap();
    img.crop_imm(a[0], a[1], a[2], a[3]).resize(a[2] * 3, a[3] * 3, image::imageops::FilterType::Nearest).save(std::env::args().nth(2).unwrap()).unwrap();
}
