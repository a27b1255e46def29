fn main() {
    for m in floquet_lab::integrators::Method::ALL {
        let i = m.info();
        println!("{:<10} {:<40} {:<6} {}", i.name, i.family, i.order, i.source);
    }
}
