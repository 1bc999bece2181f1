// Importing the package defines <pde-face>; React 19 then renders it as any tag.
import 'pde-face';
import { createRoot } from 'react-dom/client';
import { App } from './App.jsx';

createRoot(document.getElementById('root')).render(<App />);
