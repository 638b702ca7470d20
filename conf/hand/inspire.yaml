name: inspire
