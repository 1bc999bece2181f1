// Importing the package defines <pde-face> before Vue first renders it.
import 'pde-face';
import { createApp } from 'vue';
import App from './App.vue';

createApp(App).mount('#app');
