fn main() {
    println!("rodgas");
}
